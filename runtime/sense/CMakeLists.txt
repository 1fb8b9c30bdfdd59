# Sensors: camera (rendered with OpenCV), true state, tactile electrode array.
srl_add_module(NAME srl_sense DEPS srl_core opencv_core opencv_imgproc)
