# Lumen::Mesh — triangle meshes as plain arrays and their dual graph (edge neighbours, the 2013
# report's Algorithm 1), shared by the Path and Texture stages.
lumen_add_module(Mesh
  SOURCES
    lumenDualGraph.cxx
    lumenMeshCheck.cxx
    lumenMeshTopology.cxx
    lumenTriangleMesh.cxx
  PUBLIC_DEPENDS
    Lumen::Core
    VTK::CommonCore
    VTK::CommonDataModel)

if(LUMEN_BUILD_TESTING)
  add_subdirectory(Testing)
endif()
