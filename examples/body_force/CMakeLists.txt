# An out-of-tree flumen plugin, built against an installed flumen:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<flumen prefix> && cmake --build build
#   flumen run scene.json --plugin-path build
cmake_minimum_required(VERSION 3.25)
project(flumen_example_body_force LANGUAGES CXX)

find_package(flumen 0.1 REQUIRED)
flumen_add_plugin(flumen_example_body_force SOURCES constant_body_force.cpp)
