add_subdirectory(lumen)
add_subdirectory(LumenViewer)
