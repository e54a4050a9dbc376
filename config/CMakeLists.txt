# The convention layer every module may use, in two targets:
#   mien::errors  error wording and exit codes (standard library only; even the face runtime uses it)
#   mien::config  strict, self-documenting YAML records (yaml-cpp), hostile-proof JSON documents
#                 (json_input.h, nlohmann-json) and where shipped configs live
# The YAML files beside this one are the configs mien ships.
mien_module(errors SOURCES error.cpp)
if(EMSCRIPTEN)
  return()  # the WebAssembly build (web/) needs the error wording only
endif()
find_package(yaml-cpp CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
mien_module(config SOURCES schema.cpp paths.cpp LIBS mien::errors yaml-cpp nlohmann_json::nlohmann_json)
target_compile_definitions(mien_config PRIVATE MIEN_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
