# Modules in dependency order: core → formats → density → cloud → objects → hand → sim → learn → infer → choice → eval.
# A module's folder is added once it has sources.
foreach(module core formats density cloud objects hand sim learn infer choice eval)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/basin/${module}/CMakeLists.txt)
    add_subdirectory(basin/${module})
  endif()
endforeach()
add_subdirectory(cli)
