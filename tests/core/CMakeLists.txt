# Tests labelled 'core': the exploration core's stages.
add_subdirectory(perception)
add_subdirectory(planning)
