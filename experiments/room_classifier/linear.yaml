# A room-type classifier on a trained observation model's trunk: a softmax regression on its
# pooled features, trained on the map's room labels of the training frames (floc room-classifier;
# its output folder is localization.room_prior.classifier with source: classifier).
#   floc room-classifier --config experiments/room_classifier/linear.yaml --out RUN \
#     --dataset SET --set encoder.config=MODEL_RUN/config.yaml --set encoder.checkpoint=MODEL_RUN/best.pt
dataset: {path: "", train_split: train, val_split: val, test_split: test}
encoder:
  source: observation   # the single-frame trunk of a trained observation model
  config: ""            # its run's config.yaml
  checkpoint: ""        # its best.pt
classifier:
  kind: linear
  width: 160            # the trunk's input size (the observation model's images)
  height: 120
  steps: 400            # full-batch Adam steps on the cross-entropy
  lr: 0.05
  weight_decay: 0.001
  seed: 0
threads: 0
