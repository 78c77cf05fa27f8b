// The translation unit that owns the precompiled torch/torch.h (see CMakeLists.txt): every
// target that includes torch reuses the header built for this one.
