# The math of one tile: no files, no threads of its own. Each sub-library
# owns one stage; dependencies point downward only.
add_subdirectory(geometry)
add_subdirectory(coding)
add_subdirectory(dictionary)
add_subdirectory(metrics)
add_subdirectory(attributes)
add_subdirectory(codec)
