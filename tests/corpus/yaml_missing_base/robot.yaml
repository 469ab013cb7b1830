name: corpus
urdf: robot.urdf
