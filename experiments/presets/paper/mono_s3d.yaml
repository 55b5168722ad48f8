# Paper preset on Structured3D: 640 x 360 perspective frames.
images: {width: 640, height: 360}
