# An out-of-tree contact-model plugin, built against an installed seedbed:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<seedbed prefix> && cmake --build build
# gives build/walton_braun.so, which a config loads with  contact: {plugins: [build/walton_braun.so]}.
cmake_minimum_required(VERSION 3.25)
project(walton_braun LANGUAGES CXX)

find_package(seedbed 0.1 REQUIRED)
seedbed_add_plugin(walton_braun walton_braun.cc)
