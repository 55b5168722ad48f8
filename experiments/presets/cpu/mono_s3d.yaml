# CPU preset on the Structured3D layout: synth_s3d's 160 x 90 frames.
images: {width: 160, height: 90}
