# Shared settings for every Headway target: C++17, warnings, optional sanitizers.

add_library(headway_settings INTERFACE)
target_compile_features(headway_settings INTERFACE cxx_std_17)
target_compile_options(headway_settings INTERFACE -Wall -Wextra -Wpedantic)
if(HEADWAY_SANITIZE)
  target_compile_options(headway_settings INTERFACE -fsanitize=address,undefined
                                                    -fno-omit-frame-pointer)
  target_link_options(headway_settings INTERFACE -fsanitize=address,undefined)
  # Under ASan, Eigen switches to its own aligned allocator (a header before each block), while
  # Debian's unsanitized PCL allocates point clouds with the plain one: a cloud grown inside
  # libpcl and freed here would be freed the wrong way. Keep Eigen's normal allocator (glibc's
  # and ASan's malloc both return 16-byte aligned blocks on x86-64).
  target_compile_definitions(headway_settings INTERFACE EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

# headway_add_library(NAME SOURCES ... DEPENDS ...): a static stage library headway_NAME with
# public headers in include/ (headway/NAME/*.hpp) and private code in src/.
function(headway_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  add_library(headway_${name} STATIC ${ARG_SOURCES})
  add_library(headway::${name} ALIAS headway_${name})
  target_include_directories(headway_${name}
    PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(headway_${name} PUBLIC ${ARG_DEPENDS} PRIVATE headway_settings
                        ${ARG_PRIVATE_DEPENDS})
endfunction()
