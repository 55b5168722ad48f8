# Preset "paper": the paper's settings (ResNet-50, 640 x 480, epochs as in the paper). Needs the
# real data: DATA_DIR must hold gibson_f, gibson_g, gibson_t (and episodes/ for the
# pre-training, collected from the training scenes), e.g. scripts/reproduce.sh --preset paper
# --data /datasets/gibson. Without --data it generates experiments/data/paper.yaml instead.
DATA_CONFIG=experiments/data/paper.yaml
PRESET_DIR=experiments/presets/paper
SEEDS=3  # training seeds per learned row (reproduce.sh --seeds overrides)
# The trunks start from torchvision's ImageNet weights: without them the run stops here, before
# any stage (evaluating runs that exist, --eval-only, does not need them).
IMAGENET=weights/resnet50_torchvision.pt
if [ -z "${eval_only:-}" ] && [ ! -f "$IMAGENET" ]; then
  echo "reproduce.sh --preset paper: $IMAGENET does not exist: the paper preset's trunks start from torchvision's ImageNet weights; python3 scripts/export_torchvision_resnet.py --arch resnet50 --out $IMAGENET writes them where torch and torchvision are installed (experiments/presets/paper_micro/ shows the same configs with model.trunk_init and encoder.init \"\": from scratch)" >&2
  exit 2
fi
