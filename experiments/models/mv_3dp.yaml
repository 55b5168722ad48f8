# 3DP's multi-view network (3DP_m, and the multi-view branch of 3DP_f): F3Loc's cost volume,
# but over a full ResNet trunk to layer4 followed by transposed-convolution upsampling back to
# the trunk's usual output stride (BoLeiChen/FLoc@12a06bc, modules/mv/mv_depth_net.py:
# ResNet-50 to layer4, ConvTranspose2d 2048 -> 512 -> 256, stride 16 -> 4). The preset's
# mv_3dp.yaml sets the trunk and the upsampling.
model: {type: mv}
