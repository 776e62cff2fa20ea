# One library per pipeline stage, in dependency order: each may use only those listed before it.
# Core <- IO, Phantom <- Segmentation, Surface, Mesh <- Path, Texture <- Rendering <- Applications.
set(LUMEN_STAGES Core IO Phantom Segmentation Surface Mesh Path Texture Rendering)
foreach(stage IN LISTS LUMEN_STAGES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()
