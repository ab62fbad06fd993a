# Runs an exported policy with srl/policy.h alone: find_package only locates the headers.
cmake_minimum_required(VERSION 3.20)
project(run_policy CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_path(SRL_POLICY_INCLUDE_DIR srl/policy.h REQUIRED)
add_executable(run_policy run_policy.cc)
target_include_directories(run_policy PRIVATE ${SRL_POLICY_INCLUDE_DIR})
