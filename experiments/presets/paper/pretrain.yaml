# Paper preset: what every pre-training shares at the paper's settings: ResNet-50 from ImageNet
# weights at 224 px, 20 epochs, batch 64, Adam with weight decay 5e-4. data.episodes: a folder of
# captures in the layout of the synthetic benchmark's episodes/ (captures.csv + images), e.g.
# collected from Gibson's training scenes with the habitat simulator (floc plan sets it).
base: ../cpu/pretrain.yaml
images: {width: 224, height: 224}
encoder:
  trunk: {depth: 50}
  init: weights/resnet50_torchvision.pt  # scripts/export_torchvision_resnet.py
train: {epochs: 20, batch_size: 64, steps_per_epoch: 0, embed_batch: 256}
