# An algorithm plugin built outside the safe-rl-bench tree, against an installed package:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<prefix> && cmake --build build
#   safe-rl-bench --plugin-dir build --algo vpg --env cartsafe
cmake_minimum_required(VERSION 3.22)
project(srl_example_vpg LANGUAGES CXX)

find_package(SafeRLBench 1.2 REQUIRED)
srl_add_plugin(srl_vpg SOURCES vpg.cc)
