# A consumer of the installed package: cmake -DCMAKE_PREFIX_PATH=<prefix>.
cmake_minimum_required(VERSION 3.21)
project(antservo_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(antservo 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE antservo::antservo)
