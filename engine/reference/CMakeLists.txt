# reference: the Embree shadow reference and the comparison `loom shadowcheck` prints. No GL.
find_package(embree 3 REQUIRED)
loom_library(loom_reference EXPORT_NAME reference
    SOURCES
        src/shadow_reference.cpp
    PUBLIC_DEPS
        loom_scene
    PRIVATE_DEPS
        embree
)
