# ffi-map: offline map toolkit (build, inspect, check, ...)
