# The paper's room discriminator without labelled images: the room style encoder of floc
# pretrain embeds the training frames, kNN + InfoMap clusters them as in its pre-training, and
# each cluster's room type is its members' map-label histogram (the only use of labels); a
# frame's p(t | I) mixes the histograms by its softmax similarity to the centroids over tau.
#   floc room-classifier --config experiments/room_classifier/clusters.yaml --out RUN \
#     --dataset SET --set encoder.path=PRETRAIN_RUN/encoder.pt
dataset: {path: "", train_split: train, val_split: val, test_split: test}
encoder:
  source: pretrain
  path: ""              # encoder.pt of floc pretrain
  trunk: {depth: 18}    # as the pre-training's encoder.trunk
classifier:
  kind: clusters
  width: 64             # the pre-training's image size
  height: 64
  k: 10                 # the pre-training's graph and clustering (experiments/pretrain)
  min_similarity: 0.0
  trials: 2
  min_cluster_size: 4
  tau: 0.05             # the pre-training's room_style.tau
  seed: 0
threads: 0
