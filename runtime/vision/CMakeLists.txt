# vision: feature extraction (XFeat, ORB), matching, RANSAC verification, feature flow. No file, clock or
# device access beyond loading the model file.
ffi_library(vision SOURCES
  src/feature_extractor.cpp
  src/image_fit.cpp
  src/xfeat_decoder.cpp
  src/xfeat_extractor.cpp
  src/xfeat_graph_rewrite.cpp
  src/onnx_graph.cpp
  src/onednn_network.cpp
  src/orb_extractor.cpp
  src/feature_matcher.cpp
  src/shift_scale_ransac.cpp
  src/fundamental_ransac.cpp
  src/geometric_verifier.cpp
  src/feature_flow.cpp
  src/flow_estimator.cpp
  src/vision_config.cpp
  src/feature_set_codec.cpp
  src/edge_record.cpp
  src/sha256.cpp)
target_link_libraries(ffi_vision
  PUBLIC ffi::mapformat ffi::config opencv_core opencv_imgproc opencv_features2d opencv_calib3d opencv_dnn
  PRIVATE Eigen3::Eigen ffi_warnings)
target_compile_definitions(ffi_vision PRIVATE FFI_DEFAULT_SHARED_DIR="${FFI_SHARED_DIR}")
if(FFI_HAVE_ONEDNN)
  # libgomp only (oneDNN's threads; onednn_network.cpp sets their count), not -fopenmp: compiled with it,
  # Eigen would spread the matcher's products over OpenMP threads inside the tracker's own threads.
  target_link_libraries(ffi_vision PRIVATE DNNL::dnnl ${OpenMP_CXX_LIBRARIES})
  target_compile_definitions(ffi_vision PRIVATE FFI_HAVE_ONEDNN)
endif()
