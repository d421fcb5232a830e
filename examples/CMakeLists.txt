# A standalone consumer of the installed oic package:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/where/oic/is/installed && cmake --build build-examples
cmake_minimum_required(VERSION 3.25)
project(oic_examples LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)

find_package(oic 0.1 CONFIG REQUIRED)
message(STATUS "oic ${oic_VERSION} from ${oic_DIR}")

add_executable(decode decode.c)
target_link_libraries(decode PRIVATE oic::oic)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(decode PRIVATE -Wall -Wextra -Wpedantic)
endif()
