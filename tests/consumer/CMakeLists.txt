# A tiny downstream project: finds the installed underact package and links against it.
cmake_minimum_required(VERSION 3.25)
project(underact_consumer LANGUAGES CXX)
find_package(underact 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE underact::underact)
