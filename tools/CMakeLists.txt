add_executable(loom loom.cpp)
target_link_libraries(loom PRIVATE engine CLI11::CLI11)
loom_warnings(loom)
