# CPU preset, multi-view variant: a smaller batch (the cost volume holds 4 views).
train: {batch_size: 4, epochs: 3}
