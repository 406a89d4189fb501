#pragma once
// ImageFeatures (OpenCV types, float descriptors) <-> mapformat::FeatureSet (bytes as stored in a map).

#include "ffi/mapformat/map_records.hpp"
#include "ffi/vision/image_features.hpp"

namespace ffi::vision {

// Float descriptors are stored as float16 unless `encoding` says Float32 or Int8 (each row scaled to a
// largest |value| of 127 and rounded, read back as a unit vector: for descriptors compared by cosine, as
// XFeat's; a non-finite value is refused with VisionError); binary ones as they are.
mapformat::FeatureSet toFeatureSet(const ImageFeatures& features,
                                   mapformat::DescriptorEncoding float_encoding = mapformat::DescriptorEncoding::Float16);
// Throws VisionError when the stored encoding or dimension cannot be matched (e.g. unknown dim).
ImageFeatures fromFeatureSet(const mapformat::FeatureSet& set, cv::Size image_size);

}  // namespace ffi::vision
