# `basin features` end to end (run by CTest as cmake -P with BASIN and WORK_DIR).
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

function(run expected_code match)
  execute_process(COMMAND "${BASIN}" features ${ARGN}
    RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT code STREQUAL "${expected_code}")
    message(FATAL_ERROR "basin features ${ARGN}: exit ${code}, expected ${expected_code}\nstdout: ${out}\nstderr: ${err}")
  endif()
  if(NOT "${out}${err}" MATCHES "${match}")
    message(FATAL_ERROR "basin features ${ARGN}: output does not match '${match}'\nstdout: ${out}\nstderr: ${err}")
  endif()
  string(REGEX MATCHALL "\n" lines "${err}")
  list(LENGTH lines n)
  if(n GREATER 1)
    message(FATAL_ERROR "basin features ${ARGN}: the error takes ${n} lines, expected one:\n${err}")
  endif()
endfunction()

# A 21 × 21 grid, 2 mm apart, on the plane z = 0, seen from 0.5 m above.
set(body "")
foreach(i RANGE 0 20)
  foreach(j RANGE 0 20)
    string(APPEND body "${i}e-3 ${j}e-3 0\n")
  endforeach()
endforeach()
file(WRITE "${WORK_DIR}/plane.ply"
  "ply\nformat ascii 1.0\ncomment viewpoint 0.02 0.02 0.5\nelement vertex 441\n"
  "property float x\nproperty float y\nproperty float z\nend_header\n${body}")

run(0 "441 features from 441 points" --cloud "${WORK_DIR}/plane.ply" --out "${WORK_DIR}/plane.csv")
file(STRINGS "${WORK_DIR}/plane.csv" rows)
list(LENGTH rows n)
if(NOT n EQUAL 442)
  message(FATAL_ERROR "plane.csv has ${n} lines, expected 442")
endif()
list(GET rows 0 header)
if(NOT header STREQUAL "x,y,z,nx,ny,nz,k1,k2,qw,qx,qy,qz")
  message(FATAL_ERROR "plane.csv header is '${header}'")
endif()
# A flat, noise-free grid: every normal is +z (towards the viewpoint above) exactly or nearly.
list(GET rows 221 middle)
string(REPLACE "," ";" fields "${middle}")
list(GET fields 5 nz)
if(NOT nz MATCHES "^(1|0\\.9999)")
  message(FATAL_ERROR "plane.csv row 221: nz = ${nz}, expected 1: ${middle}")
endif()

run(0 "features from 441 points \\(radius 0.005" --cloud "${WORK_DIR}/plane.ply" --out "${WORK_DIR}/small.csv" --feature-radius 0.005)
run(0 "voxel" --cloud "${WORK_DIR}/plane.ply" --out "${WORK_DIR}/voxel.csv" --voxel 0.01)
run(0 "--feature-radius" --help)

# Bad input: exit non-zero, one line naming the file or value, and no output file.
file(WRITE "${WORK_DIR}/empty.ply" "")
file(WRITE "${WORK_DIR}/three.ply"
  "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
  "0 0 0\n1 0 0\n0 1 0\n")
file(WRITE "${WORK_DIR}/truncated.ply"
  "ply\nformat ascii 1.0\nelement vertex 30\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
  "0 0 0\n1 0 0\n0 1 0\n")
run(1 "empty.ply: empty file" --cloud "${WORK_DIR}/empty.ply" --out "${WORK_DIR}/bad1.csv")
run(1 "three.ply: 3 points, fewer than the minimum 10" --cloud "${WORK_DIR}/three.ply" --out "${WORK_DIR}/bad2.csv")
run(1 "truncated.ply: element 'vertex' 3: unexpected end of data" --cloud "${WORK_DIR}/truncated.ply" --out "${WORK_DIR}/bad3.csv")
run(1 "missing.pcd: no such file" --cloud "${WORK_DIR}/missing.pcd" --out "${WORK_DIR}/bad4.csv")
run(1 "no point has 10 neighbours" --cloud "${WORK_DIR}/plane.ply" --out "${WORK_DIR}/bad5.csv" --feature-radius 0.0001)
run(2 "radius must be positive" --cloud "${WORK_DIR}/plane.ply" --out "${WORK_DIR}/bad6.csv" --feature-radius -1)
run(1 "does not exist" --cloud "${WORK_DIR}/plane.ply" --out "${WORK_DIR}/no/such/dir/out.csv")
execute_process(COMMAND "${BASIN}" features --out "${WORK_DIR}/bad7.csv" RESULT_VARIABLE code ERROR_VARIABLE err)
if(NOT code EQUAL 2 OR NOT err MATCHES "--cloud is required")
  message(FATAL_ERROR "basin features without --cloud: exit ${code}: ${err}")
endif()
foreach(k RANGE 1 7)
  if(EXISTS "${WORK_DIR}/bad${k}.csv")
    message(FATAL_ERROR "bad${k}.csv was left behind")
  endif()
endforeach()
file(GLOB leftovers "${WORK_DIR}/.*.tmp.*")
if(leftovers)
  message(FATAL_ERROR "temporary files left behind: ${leftovers}")
endif()
