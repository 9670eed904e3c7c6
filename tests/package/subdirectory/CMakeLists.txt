# A consumer that builds antservo from its source tree: -DANTSERVO_SOURCE=<tree>.
cmake_minimum_required(VERSION 3.21)
project(antservo_subdirectory_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
add_subdirectory(${ANTSERVO_SOURCE} antservo)
add_executable(consumer ../consumer/main.cpp)
target_link_libraries(consumer PRIVATE antservo::linear)
