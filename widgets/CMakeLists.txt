# widgets: Qt 5.15 / Qwt 6.1.4 views and the figure renderer. Qwt stays out of the public headers.
find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets Svg PrintSupport)
find_package(PkgConfig REQUIRED)
# Imported targets' include directories are SYSTEM for consumers, so Qwt's warnings stay out.
pkg_check_modules(QWT REQUIRED IMPORTED_TARGET Qt5Qwt6)

file(GLOB RIGBENCH_WIDGETS_SOURCES CONFIGURE_DEPENDS
     "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp" "${CMAKE_CURRENT_SOURCE_DIR}/*.h")
add_library(rigbench_widgets STATIC ${RIGBENCH_WIDGETS_SOURCES})
set_target_properties(rigbench_widgets PROPERTIES AUTOMOC ON)
rigbench_target(rigbench_widgets)
target_compile_definitions(rigbench_widgets PUBLIC
  QT_NO_CAST_FROM_ASCII QT_NO_CAST_TO_ASCII QT_USE_QSTRINGBUILDER QT_NO_FOREACH)
# Qwt is PUBLIC for the internal headers' tests and for app/ (live plots); public headers of this
# library still have no Qwt types. Svg is PUBLIC so that tests can read the SVG files back.
target_link_libraries(rigbench_widgets
  PUBLIC rigbench_core Qt5::Widgets Qt5::Svg PkgConfig::QWT
  PRIVATE Qt5::PrintSupport)
# The live plot reads hw telemetry; the run browser reads the run database.
foreach(layer db hw)
  if(TARGET rigbench_${layer})
    target_link_libraries(rigbench_widgets PUBLIC rigbench_${layer})
  endif()
endforeach()
