# The native module _rovis, placed inside the pure-Python package `rovis` in build/python/.
# pybind11 would add -flto unless told otherwise; its serial link is the slowest step of a build,
# and the core is already optimized per library.
if(NOT DEFINED CMAKE_INTERPROCEDURAL_OPTIMIZATION)
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
endif()
pybind11_add_module(_rovis MODULE
  module.cpp declare_errors.cpp declare_text.cpp declare_phonology.cpp declare_tracks.cpp declare_deform.cpp
  declare_circular.cpp declare_wolf.cpp declare_speech.cpp)
target_link_libraries(_rovis PRIVATE rovis::io rovis::deform)
rovis_set_warnings(_rovis)
# pybind11's own headers trip -Wold-style-cast/-Wconversion; they are not ours to fix.
target_compile_options(_rovis PRIVATE -Wno-old-style-cast -Wno-conversion -Wno-sign-conversion -Wno-shadow)

set(ROVIS_PYTHON_PACKAGE_DIR "${CMAKE_BINARY_DIR}/python/rovis" CACHE INTERNAL "")
set_target_properties(_rovis PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${ROVIS_PYTHON_PACKAGE_DIR}")

set(pure_python python/rovis/__init__.py python/rovis/__init__.pyi python/rovis/py.typed)
foreach(file IN LISTS pure_python)
  get_filename_component(name "${file}" NAME)
  add_custom_command(TARGET _rovis POST_BUILD
    COMMAND "${CMAKE_COMMAND}" -E copy_if_different "${CMAKE_CURRENT_SOURCE_DIR}/${file}"
            "${ROVIS_PYTHON_PACKAGE_DIR}/${name}" VERBATIM)
endforeach()
