# Lumen::IO — reading and writing volumes, meshes and textures; the ITK->VTK image hand-over.
lumen_add_module(IO
  SOURCES
    lumenVolumeIO.cxx
  PUBLIC_DEPENDS
    Lumen::Core
    VTK::CommonDataModel)
