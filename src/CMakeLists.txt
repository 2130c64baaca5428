# Modules in dependency order: core → density → cloud → objects → hand → sim → learn → infer → choice → eval.
# A module's folder is added once it has sources.
foreach(module core density cloud objects hand sim learn infer choice eval)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/basin/${module}/CMakeLists.txt)
    add_subdirectory(basin/${module})
  endif()
endforeach()
add_subdirectory(cli)
