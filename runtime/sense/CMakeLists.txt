# Sensors: camera (rendered with OpenCV), true state, tactile electrode array; image files.
srl_add_module(NAME srl_sense DEPS srl_core opencv_core opencv_imgproc opencv_imgcodecs)
