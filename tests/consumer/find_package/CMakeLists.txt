cmake_minimum_required(VERSION 3.20)
project(hympo_consumer_find_package LANGUAGES CXX)
find_package(hympo 0.1 REQUIRED)
add_executable(consumer ../consumer.cpp)
target_link_libraries(consumer PRIVATE hympo::hympo hympo::kernels)  # the kernels: optional, installed with hympo
