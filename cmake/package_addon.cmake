# cmake -DADDON_PARENT=dir -DADDON_NAME=name -DOUTPUT=file.zip -P package_addon.cmake
# Zips ADDON_PARENT/ADDON_NAME with ADDON_NAME/ at the top of the archive, as Blender's
# Install Add-on and extension install both require; caches and editor files stay out.
file(GLOB_RECURSE files RELATIVE "${ADDON_PARENT}" "${ADDON_PARENT}/${ADDON_NAME}/*")
list(FILTER files EXCLUDE REGEX "(__pycache__|\\.pyc$|~$|\\.swp$)")
list(SORT files)
get_filename_component(out_dir "${OUTPUT}" DIRECTORY)
file(MAKE_DIRECTORY "${out_dir}")
file(REMOVE "${OUTPUT}")
execute_process(COMMAND "${CMAKE_COMMAND}" -E tar cf "${OUTPUT}" --format=zip -- ${files}
                WORKING_DIRECTORY "${ADDON_PARENT}" RESULT_VARIABLE result)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "could not write ${OUTPUT}")
endif()
