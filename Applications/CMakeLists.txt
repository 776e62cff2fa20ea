add_subdirectory(lumen)
