# Lumen::Phantom — the synthetic upper-GI phantom with exact ground truth.
lumen_add_module(Phantom
  SOURCES
    lumenPhantom.cxx
  PUBLIC_DEPENDS
    Lumen::Core
    Lumen::IO)
