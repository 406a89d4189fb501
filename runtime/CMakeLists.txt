# runtime: the on-robot side. vision first (the toolkit uses it too), then teach and repeat.
add_subdirectory(vision)
add_subdirectory(repeat)
add_subdirectory(teach)
