# One library per pipeline stage, in dependency order: each may use only those listed before it.
# Core <- IO, Phantom, Mesh <- Segmentation, Surface, Path, Texture <- Pipeline <- Rendering <-
# Applications.
set(LUMEN_STAGES Core IO Phantom Mesh Segmentation Surface Path Texture Pipeline Rendering)
foreach(stage IN LISTS LUMEN_STAGES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()
