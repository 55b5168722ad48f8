# CPU preset, multi-view variant: a smaller batch (a sample holds 4 views). The epochs are the
# single-frame rows': each training image is seen as often (tests/configs_test.cpp).
train: {batch_size: 4}
