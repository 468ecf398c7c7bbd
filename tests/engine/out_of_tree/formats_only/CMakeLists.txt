# An algorithm library's view of an installed visatec: the value formats alone,
# without the engine, oneTBB or yaml-cpp.
cmake_minimum_required(VERSION 3.22)
project(visatec_formats_only LANGUAGES CXX)
find_package(visatec REQUIRED)
get_target_property(interface visatec::visatec_formats INTERFACE_LINK_LIBRARIES)
if(interface MATCHES "engine|tbb|TBB|yaml")
  message(FATAL_ERROR "visatec::visatec_formats brings in more than the formats: ${interface}")
endif()
add_executable(formats_only formats_only.cpp)
target_link_libraries(formats_only PRIVATE visatec::visatec_formats)
set_target_properties(formats_only PROPERTIES CXX_STANDARD 20 CXX_STANDARD_REQUIRED ON)
