# Compiler options shared by every Standee target: strict warnings and the sanitizer build.
add_library(standee_options INTERFACE)
target_compile_options(standee_options INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
  -Woverloaded-virtual -Wimplicit-fallthrough -Wformat=2>
  $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra -Wpedantic>)
if(STANDEE_STRICT)
  target_compile_options(standee_options INTERFACE -Werror)
endif()
if(STANDEE_SANITIZE)
  target_compile_options(standee_options INTERFACE -fsanitize=address,undefined
    -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(standee_options INTERFACE -fsanitize=address,undefined)
  # GCC 12's flow analysis is confused by sanitizer instrumentation and reports false
  # maybe-uninitialized warnings inside libstdc++ (std::regex, std::function); the normal build
  # keeps the warning.
  target_compile_options(standee_options INTERFACE $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
endif()
if(STANDEE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "STANDEE_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14 "
                        "-DCMAKE_C_COMPILER=clang-14")
  endif()
  # Every library the fuzz targets link is instrumented for coverage and checked by ASan + UBSan;
  # the targets themselves add -fsanitize=fuzzer (libFuzzer's main).
  target_compile_options(standee_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined
    -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(standee_options INTERFACE -fsanitize=address,undefined)
endif()
if(STANDEE_TSAN)
  target_compile_options(standee_options INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(standee_options INTERFACE -fsanitize=thread)
endif()
