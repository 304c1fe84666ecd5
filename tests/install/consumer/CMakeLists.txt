# A consumer of an installed iseam, found with find_package (test_install.sh).
cmake_minimum_required(VERSION 3.16)
project(iseam_consumer C)
find_package(iseam REQUIRED)
add_executable(consumer consumer.c)
target_link_libraries(consumer PRIVATE iseam::iseam)
