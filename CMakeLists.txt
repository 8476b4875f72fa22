cmake_minimum_required(VERSION 3.18)
project(fss VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(FSS_WERROR "Treat warnings as errors" OFF)
option(FSS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BUILD_SHARED_LIBS "Build libfss as a shared library" ON)

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)
pkg_check_modules(PLPLOT IMPORTED_TARGET plplot)
find_package(Threads REQUIRED)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter)
add_compile_definitions(_POSIX_C_SOURCE=200809L _DEFAULT_SOURCE)
if(FSS_WERROR)
  add_compile_options(-Werror)
endif()
if(FSS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# version and git revision, recorded in every output file
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE FSS_GIT_REV OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT FSS_GIT_REV)
  set(FSS_GIT_REV "unknown")
endif()
configure_file(src/version.h.in ${CMAKE_BINARY_DIR}/generated/fss_version.h @ONLY)

# libfss: every source file under src/ (files are named after the physical subsystem)
file(GLOB FSS_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*/*.c ${CMAKE_SOURCE_DIR}/src/*.c)
add_library(fss ${FSS_SOURCES})
set_target_properties(fss PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
                                     C_VISIBILITY_PRESET default POSITION_INDEPENDENT_CODE ON)
target_include_directories(fss
  PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(fss PRIVATE PkgConfig::GSL PkgConfig::JANSSON Threads::Threads m)

# the fss command-line tool
file(GLOB FSS_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cli/*.c)
add_executable(fss_cli ${FSS_CLI_SOURCES})
set_target_properties(fss_cli PROPERTIES OUTPUT_NAME fss)
target_include_directories(fss_cli PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/cli ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(fss_cli PRIVATE fss PkgConfig::GSL PkgConfig::JANSSON Threads::Threads m)
if(PLPLOT_FOUND)
  target_link_libraries(fss_cli PRIVATE PkgConfig::PLPLOT)
  target_compile_definitions(fss_cli PRIVATE FSS_HAVE_PLPLOT=1)
endif()
set_target_properties(fss_cli PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

# tests: one executable per tests/test_*.c, all run through CTest
enable_testing()
file(GLOB FSS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/test_*.c)
foreach(src ${FSS_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/tests ${CMAKE_BINARY_DIR}/generated)
  target_link_libraries(${name} PRIVATE fss PkgConfig::GSL PkgConfig::JANSSON Threads::Threads m)
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "FSS_BIN=$<TARGET_FILE:fss_cli>;FSS_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endforeach()
# shell-level tests of the command-line tool and the installed library
file(GLOB FSS_SH_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/test_*.sh)
foreach(src ${FSS_SH_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_test(NAME ${name} COMMAND bash ${src})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT
    "FSS_BIN=$<TARGET_FILE:fss_cli>;FSS_SOURCE_DIR=${CMAKE_SOURCE_DIR};FSS_BUILD_DIR=${CMAKE_BINARY_DIR}")
endforeach()
# the Python package's test reports "skipped" where no Python with numpy and cffi exists
set_tests_properties(test_python PROPERTIES SKIP_RETURN_CODE 77)

# benchmarks are built but never run as tests
file(GLOB FSS_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/bench_*.c)
foreach(src ${FSS_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/src)
  target_link_libraries(${name} PRIVATE fss PkgConfig::GSL m)
endforeach()

# install: library, headers, pkg-config file, CLI
install(TARGETS fss fss_cli
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/fss DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
configure_file(fss.pc.in ${CMAKE_BINARY_DIR}/fss.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/fss.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
