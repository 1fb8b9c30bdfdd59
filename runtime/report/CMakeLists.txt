# Run records, tables and figures; PNG output through OpenCV's image codecs.
srl_add_module(NAME srl_report DEPS srl_core opencv_core opencv_imgproc opencv_imgcodecs)
