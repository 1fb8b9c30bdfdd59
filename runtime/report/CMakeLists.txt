# Run records, tables and figures, and every image file srl writes (PNG through OpenCV).
srl_add_module(NAME srl_report DEPS srl_core opencv_core opencv_imgproc opencv_imgcodecs)
