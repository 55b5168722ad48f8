// The translation unit that compiles the precompiled <torch/torch.h> shared by the
// LibTorch-using targets (CMakeLists.txt, FLOC_TORCH_PCH).
