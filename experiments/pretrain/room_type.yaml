# Positive control (uses room labels; not a method of the paper): the same images (cleaned),
# encoder and budget as room_style.yaml, trained with cross-entropy on each capture's true room
# type (captures_eval_only.csv). It bounds what room-type knowledge in the encoder can give the
# bench; the clustering is computed for the log only.
method: room_type
room_type: {}
