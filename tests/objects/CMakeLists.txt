basin_add_test(NAME test_objects
  SOURCES test_mesh_builder.cpp test_mass_properties.cpp test_shapes.cpp test_catalogue.cpp test_proxy.cpp
  LIBS basin::objects)

# The `basin objects` and `basin sense` commands, run as a user would.
set(objects_cli_out ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
function(basin_objects_cli_test name code)
  cmake_parse_arguments(T "" "MATCH;LAST;PRODUCES;LEAVES_NO;SETUP;REQUIRES" "ARGS" ${ARGN})
  add_test(NAME objects.cli.${name}
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:basin> "-DARGS=${T_ARGS}" -DCODE=${code} "-DMATCH=${T_MATCH}"
            "-DLAST=${T_LAST}" "-DPRODUCES=${T_PRODUCES}" "-DLEAVES_NO=${T_LEAVES_NO}" -DOUT_DIR=${objects_cli_out}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake)
  set_tests_properties(objects.cli.${name} PROPERTIES LABELS cli)
  if(T_SETUP)
    set_tests_properties(objects.cli.${name} PROPERTIES FIXTURES_SETUP ${T_SETUP})
  endif()
  if(T_REQUIRES)
    set_tests_properties(objects.cli.${name} PROPERTIES FIXTURES_REQUIRED ${T_REQUIRES})
  endif()
endfunction()

set(o ${objects_cli_out})
basin_objects_cli_test(help 0 MATCH "--export" ARGS objects --help)
basin_objects_cli_test(list 0 MATCH "colander +train.*mug_round +test" ARGS objects --list)
basin_objects_cli_test(list_json 0 MATCH "\"name\": \"saucepan\"" ARGS objects --list --set train --json)
# validation: the objects reproduce's default does not use (train, extra, the test set's last).
basin_objects_cli_test(list_validation 0 MATCH "^name[^\n]*\ncolander [^\n]*\nsaucepan [^\n]*\nbowl_small .*\nice_bucket +test"
                       ARGS objects --list --set validation)
basin_objects_cli_test(list_dev 0 MATCH "^name[^\n]*\ntea_mug +dev " ARGS objects --list --set dev)
basin_objects_cli_test(list_bad_set 2 MATCH "--set must be train, test, extra, dev, validation or real" ARGS objects --list --set nosuch)
# real: the 20 real scanned meshes of data/objects/real, with their masses from the side-cars
basin_objects_cli_test(list_real 0 MATCH "^name[^\n]*\n002_master_chef_can +real +[a-z]+ +[0-9.]+ [0-9.]+ [0-9.]+ +0\.414 .*\n077_rubiks_cube +real"
                       ARGS objects --list --set real)
basin_objects_cli_test(no_action 2 MATCH "--list" ARGS objects)
basin_objects_cli_test(export_ply 0 MATCH "triangles" PRODUCES ${o}/jug.ply SETUP objects_jug_ply
                       ARGS objects --export jug --out ${o}/jug.ply)
basin_objects_cli_test(export_shapes_stl 0 MATCH "simulator shapes" PRODUCES ${o}/kettle_shapes.stl
                       ARGS objects --export kettle --shapes --out ${o}/kettle_shapes.stl)
basin_objects_cli_test(export_bad_name 2 MATCH "valid names: colander, saucepan" LEAVES_NO ${o}/nosuch.obj
                       ARGS objects --export nosuch --out ${o}/nosuch.obj)
basin_objects_cli_test(export_bad_extension 2 MATCH "\\.obj, \\.ply or \\.stl" LEAVES_NO ${o}/mug.txt
                       ARGS objects --export mug_round --out ${o}/mug.txt)
basin_objects_cli_test(sense_object 0 LAST "^coverage: 0\\.[0-9][0-9][0-9]$" PRODUCES ${o}/mug.pcd
                       ARGS sense --object mug_round --seed 3 --out ${o}/mug.pcd)
basin_objects_cli_test(sense_mesh 0 LAST "^coverage: 0\\.[0-9][0-9][0-9]$" PRODUCES ${o}/jug_view.ply REQUIRES objects_jug_ply
                       ARGS sense --mesh ${o}/jug.ply --azimuth 120 --elevation 35 --distance 0.7 --noise 0.001 --out ${o}/jug_view.ply)
basin_objects_cli_test(sense_real_object 0 LAST "^coverage: 0\\.[0-9][0-9][0-9]$" PRODUCES ${o}/apple.pcd
                       ARGS sense --object 013_apple --seed 3 --out ${o}/apple.pcd)
basin_objects_cli_test(sense_unknown_object 2 MATCH "unknown object 'nosuch'" LEAVES_NO ${o}/nosuch.pcd
                       ARGS sense --object nosuch --out ${o}/nosuch.pcd)
basin_objects_cli_test(sense_missing_mesh 1 MATCH "missing.ply" LEAVES_NO ${o}/missing_view.pcd
                       ARGS sense --mesh ${o}/missing.ply --out ${o}/missing_view.pcd)
basin_objects_cli_test(sense_bad_extension 2 MATCH "\\.pcd or \\.ply" LEAVES_NO ${o}/mug.xyz
                       ARGS sense --object mug_round --out ${o}/mug.xyz)
basin_objects_cli_test(sense_bad_noise 2 MATCH "noise_m" LEAVES_NO ${o}/noisy.pcd
                       ARGS sense --object can --noise -1 --out ${o}/noisy.pcd)
basin_objects_cli_test(sense_object_and_mesh 2 MATCH "exactly one" LEAVES_NO ${o}/both.pcd
                       ARGS sense --object can --mesh ${o}/jug.ply --out ${o}/both.pcd)
basin_objects_cli_test(sense_scale_without_mesh 2 MATCH "--scale" LEAVES_NO ${o}/scaled.pcd
                       ARGS sense --object can --scale 2 --out ${o}/scaled.pcd)
# A user's mesh as basin reads it (objects --mesh): units, up axis and mass, shared by every
# command that takes --mesh or --meshes. jug.ply is the jug's mesh in metres (0.186 x 0.136 x 0.205).
basin_objects_cli_test(inspect_mesh 0 MATCH "dimensions x y z: 0.186 0.136 0.205 m.*default view sees [0-9]+ %"
                       REQUIRES objects_jug_ply ARGS objects --mesh ${o}/jug.ply)
basin_objects_cli_test(inspect_mesh_up_y 0 MATCH "dimensions x y z: 0.186 0.205 0.136 m \\(after scale 1, up \\+y\\)"
                       REQUIRES objects_jug_ply ARGS objects --mesh ${o}/jug.ply --up +y)
basin_objects_cli_test(inspect_mesh_mass 0 MATCH "\"mass_kg\": 0.5,"
                       REQUIRES objects_jug_ply ARGS objects --mesh ${o}/jug.ply --mass 0.5 --json)
# A mesh in millimetres read as metres: refused, naming the file and its size.
basin_objects_cli_test(inspect_mesh_millimetres 1 MATCH "jug.ply: mesh 'jug' spans 205 m at its widest.*needs scale 0.001"
                       REQUIRES objects_jug_ply ARGS objects --mesh ${o}/jug.ply --scale 1000)
basin_objects_cli_test(sense_mesh_millimetres 1 MATCH "spans 205 m" LEAVES_NO ${o}/jug_mm.pcd REQUIRES objects_jug_ply
                       ARGS sense --mesh ${o}/jug.ply --scale 1000 --out ${o}/jug_mm.pcd)
basin_objects_cli_test(sense_mesh_bad_up 2 MATCH "unknown up axis 'w'; valid: \\+z, -z" LEAVES_NO ${o}/jug_w.pcd
                       REQUIRES objects_jug_ply ARGS sense --mesh ${o}/jug.ply --up w --out ${o}/jug_w.pcd)
basin_objects_cli_test(sense_up_without_mesh 2 MATCH "sense: --up applies to --mesh only" LEAVES_NO ${o}/up.pcd
                       ARGS sense --object can --up y --out ${o}/up.pcd)
basin_objects_cli_test(inspect_mesh_nan_mass 2 MATCH "mass must be finite and >= 0.*got nan"
                       REQUIRES objects_jug_ply ARGS objects --mesh ${o}/jug.ply --mass nan)
basin_objects_cli_test(list_with_mass 2 MATCH "objects: --mass applies to --mesh only" ARGS objects --list --mass 1)
# Every command that reads a user mesh says what it made of it (stderr), and warns when the
# mesh would topple from its rest pose (here the jug laid on its side by a wrong --up).
basin_objects_cli_test(sense_mesh_announced 0 MATCH "sense: [^\n]*jug.ply: 0.186 x 0.136 x 0.205 m, [0-9.]+ kg \\(user mesh, closed"
                       PRODUCES ${o}/jug_told.pcd REQUIRES objects_jug_ply ARGS sense --mesh ${o}/jug.ply --out ${o}/jug_told.pcd)
basin_objects_cli_test(sense_mesh_on_its_side 0 MATCH "sense: warning: jug would topple from its rest pose.*is --up \\+x the mesh's up axis"
                       PRODUCES ${o}/jug_side.pcd REQUIRES objects_jug_ply ARGS sense --mesh ${o}/jug.ply --up +x --out ${o}/jug_side.pcd)
# A mesh's own import settings (FILE.json beside FILE) replace the flags for that mesh; a bad
# one is refused naming the sidecar and the key. The jug is exported twice under other names
# so that no other test's jug.ply has a sidecar.
basin_objects_cli_test(export_jug_half 0 MATCH "triangles" PRODUCES ${o}/jug_half.ply SETUP objects_jug_half
                       ARGS objects --export jug --out ${o}/jug_half.ply)
basin_objects_cli_test(export_jug_typo 0 MATCH "triangles" PRODUCES ${o}/jug_typo.ply SETUP objects_jug_typo
                       ARGS objects --export jug --out ${o}/jug_typo.ply)
foreach(s half typo)
  add_test(NAME objects.cli.sidecar_${s}
           COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/data/jug_${s}.ply.json ${o}/jug_${s}.ply.json)
  set_tests_properties(objects.cli.sidecar_${s} PROPERTIES LABELS cli FIXTURES_SETUP objects_jug_${s})
endforeach()
basin_objects_cli_test(inspect_mesh_sidecar 0
                       MATCH "dimensions x y z: 0.093 0.068 0.102 m \\(after scale 0.5, up \\+z, from [^\n]*jug_half.ply.json\\).*mass 0.300 kg"
                       REQUIRES objects_jug_half ARGS objects --mesh ${o}/jug_half.ply --scale 2)
basin_objects_cli_test(sense_mesh_sidecar 0 MATCH "sense: [^\n]*jug_half.ply: import from [^\n]*jug_half.ply.json: scale 0.5, up \\+z, mass 0.3 kg"
                       PRODUCES ${o}/jug_half.pcd REQUIRES objects_jug_half ARGS sense --mesh ${o}/jug_half.ply --out ${o}/jug_half.pcd)
basin_objects_cli_test(sense_mesh_bad_sidecar 1 MATCH "jug_typo.ply.json: unknown key \"mas\" \\(known: scale, up, density, mass_kg\\)"
                       LEAVES_NO ${o}/jug_typo.pcd REQUIRES objects_jug_typo ARGS sense --mesh ${o}/jug_typo.ply --out ${o}/jug_typo.pcd)
