#pragma once
// XFeat's 8x8 unfold as one convolution: the same network, a fifth less time in OpenCV 4.6's DNN.
//
// XFeat's keypoint head reads the normalised image rearranged into 64 channels of 60x80 cells (space
// to depth: channel c = 8 dy + dx of cell (y, x) holds pixel (8y + dy, 8x + dx)). The ONNX export
// spells this as 847 nodes (60 row slices and 80 column slices, their transposes and unsqueezes, two
// concats, a reshape, a 5-D transpose and the constants they read) that OpenCV 4.6 runs as separate layers: 7.0 of the forward pass's
// 35 ms on 2 cores (getPerfProfile, session 35). A convolution with a 64x1x8x8 one-hot kernel and
// stride 8 computes exactly the same tensor (each output is one input times 1 plus zeros), in well
// under a millisecond.
//
// The rewrite finds the block by structure, not by name: the first input of a Conv that is made from
// exactly one other tensor through data-movement nodes only (Slice, Transpose, Unsqueeze, Squeeze,
// Concat, Reshape, Constant) whose intermediate results nothing else reads. It does not prove that the
// block is a space-to-depth of this order, nor that its source has one channel: the result is a
// candidate, and XFeatExtractor runs both networks on a probe image and keeps the rewritten one only when
// their outputs agree (xfeat_extractor.cpp). Only the first convolution with such a block is rewritten.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace ffi::vision {

struct UnfoldRewrite {
  std::string onnx;             // the rewritten model, for cv::dnn::readNetFromONNX(buffer)
  std::string source_tensor;    // the tensor the block rearranged (XFeat: the normalised image)
  std::string unfolded_tensor;  // the block's result, now the convolution's output
  std::size_t nodes_removed = 0;  // constants the block shares with other nodes are kept, not counted
};

// The model with its unfold block replaced by a strided one-hot convolution of `block` x `block`
// pixels, or nullopt when the graph has no such block. Throws VisionError when the bytes are not ONNX.
std::optional<UnfoldRewrite> rewriteUnfoldAsConvolution(std::string_view onnx_bytes, int block = 8);

}  // namespace ffi::vision
