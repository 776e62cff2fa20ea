add_executable(lumen
  lumen.cxx
  lumenCli.cxx
  lumenCommandConvert.cxx
  lumenCommandInfo.cxx
  lumenCommandPhantom.cxx
  lumenCommandRun.cxx)
target_link_libraries(lumen PRIVATE Lumen::Core Lumen::IO Lumen::Phantom CLI11::CLI11)
target_compile_definitions(lumen PRIVATE LUMEN_VERSION="${PROJECT_VERSION}")
lumen_set_warnings(lumen)
