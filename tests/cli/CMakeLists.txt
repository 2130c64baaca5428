# The `basin` command's contract: --help and --version exit 0; bad usage exits 2;
# a subcommand that is not built yet says so and exits 1.
function(basin_cli_test name code match)
  add_test(NAME cli.${name}
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:basin> "-DARGS=${ARGN}" -DCODE=${code} "-DMATCH=${match}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
  set_tests_properties(cli.${name} PROPERTIES LABELS cli)
endfunction()
basin_cli_test(version 0 "basin ${PROJECT_VERSION}" --version)
basin_cli_test(help 0 "Subcommands:" --help)
basin_cli_test(no_subcommand 2 "subcommand is required")
basin_cli_test(unknown_subcommand 2 "nosuch" nosuch)
basin_cli_test(unknown_option 2 "--bogus" --bogus)
basin_cli_test(execute_bad_pad_rolling 2 "--pad-rolling must be finite and >= 0"
               execute --grasp none.json --object jug --out t.json --pad-rolling -0.001)
basin_cli_test(evaluate_bad_pad_spinning 2 "--pad-spinning must be finite and >= 0"
               evaluate --models none --objects jug --out r.csv --pad-spinning nan)
basin_cli_test(reproduce_bad_pad_rolling 2 "--pad-rolling must be finite and >= 0"
               reproduce --out never --pad-rolling inf)
# --start-penetration: how deep the cloud may be inside the open hand where a plan starts, >= 0 (inf: unchecked).
basin_cli_test(infer_bad_start_penetration 2 "--start-penetration must be >= 0"
               infer --models none --cloud none.pcd --out g.json --start-penetration -0.001)
basin_cli_test(evaluate_nan_start_penetration 2 "--start-penetration must be >= 0"
               evaluate --models none --objects jug --out r.csv --start-penetration nan)
basin_cli_test(reproduce_bad_start_penetration 2 "--start-penetration must be >= 0"
               reproduce --out never --start-penetration -1)
# --optimizer names one of the population strategy's optimisers; checked before any file is read.
basin_cli_test(infer_unknown_optimizer 2 "unknown optimiser 'anneal'"
               infer --models none --cloud none.pcd --out g.json --optimizer anneal)
basin_cli_test(infer_bad_budget 2 "--budget must be >= 0"
               infer --models none --cloud none.pcd --out g.json --optimizer ceres --budget -5)
basin_cli_test(reproduce_unknown_optimizer 2 "unknown optimiser 'lbfgs'"
               reproduce --out never --optimizer lbfgs)
basin_cli_test(demonstrate_bad_pad_spinning 2 "--pad-spinning must be finite and >= 0"
               demonstrate --out never --pad-spinning -1)
basin_cli_test(demonstrate_negative_re_aim 2 "--re-aim must be >= 0, got -1"
               demonstrate --out never --re-aim -1)
# --friction (the hand-object μ, shared with --pad-*): omitted, each object's own; given, > 0.
basin_cli_test(execute_zero_friction 2 "--friction must be finite and > 0"
               execute --grasp none.json --object jug --out t.json --friction 0)
basin_cli_test(reproduce_nan_friction 2 "--friction must be finite and > 0"
               reproduce --out never --friction nan)
basin_cli_test(demonstrate_negative_friction 2 "--friction must be finite and > 0"
               demonstrate --out never --friction -0.5)
# --tendon-max (the tendon's cap, with the pad flags): > 0.
basin_cli_test(execute_zero_tendon_max 2 "--tendon-max must be finite and > 0"
               execute --grasp none.json --object jug --out t.json --tendon-max 0)
basin_cli_test(reproduce_inf_tendon_max 2 "--tendon-max must be finite and > 0"
               reproduce --out never --tendon-max inf)
# --tendon-stiffness and --joint-damping (the tendon's stiffness, the joints' damping): > 0.
basin_cli_test(execute_negative_tendon_stiffness 2 "--tendon-stiffness must be finite and > 0, got -1"
               execute --grasp none.json --object jug --out t.json --tendon-stiffness -1)
basin_cli_test(reproduce_nan_joint_damping 2 "--joint-damping must be finite and > 0, got nan"
               reproduce --out never --joint-damping nan)
# --squeeze (seconds of the squeeze after closing, with the pad flags): >= 0.
basin_cli_test(execute_negative_squeeze 2 "--squeeze must be finite and >= 0, got -1"
               execute --grasp none.json --object jug --out t.json --squeeze -1)
basin_cli_test(reproduce_nan_squeeze 2 "--squeeze must be finite and >= 0, got nan"
               reproduce --out never --squeeze nan)
# --wall-box-width (the simulated walls' rings of boxes, with the pad flags): in [0.005, 0.1] m.
basin_cli_test(reproduce_fine_wall_box_width 2 "--wall-box-width must be in \\[0.005, 0.1\\] m, got 0.001000"
               reproduce --out never --wall-box-width 0.001)
basin_cli_test(execute_nan_wall_box_width 2 "--wall-box-width must be in \\[0.005, 0.1\\] m, got nan"
               execute --grasp none.json --object jug --out t.json --wall-box-width nan)
basin_cli_test(demonstrate_wide_wall_box_width 2 "--wall-box-width must be in \\[0.005, 0.1\\] m, got 0.200000"
               demonstrate --out never --wall-box-width 0.2)
# The contact models' position bandwidth of the models reproduce learns: checked before learning.
basin_cli_test(reproduce_bad_sigma_position 2 "--sigma-position: .*sigma_position must be finite and > 0, got -0.001"
               reproduce --out never --sigma-position -0.001)
basin_cli_test(reproduce_nan_sigma_position 2 "--sigma-position: .*sigma_position must be finite and > 0, got nan"
               reproduce --out never --sigma-position nan)
# The query densities' cut-off (in sigma_p): checked before learning.
basin_cli_test(reproduce_zero_cutoff 2 "--cutoff: .*cutoff_sigmas must be finite and > 0, got 0"
               reproduce --out never --cutoff 0)
basin_cli_test(reproduce_nan_cutoff 2 "--cutoff: .*cutoff_sigmas must be finite and > 0, got nan"
               reproduce --out never --cutoff nan)
# --jobs: placements run at once (results do not depend on it), >= 1.
basin_cli_test(reproduce_zero_jobs 2 "--jobs must be >= 1"
               reproduce --out never --jobs 0)
basin_cli_test(evaluate_zero_jobs 2 "--jobs must be >= 1"
               evaluate --models none --objects jug --out r.csv --jobs 0)
# --selection: per-type or across-types, checked before any file is read.
basin_cli_test(reproduce_unknown_selection 2 "--selection: unknown value 'both' \\(known: per-type, across-types\\)"
               reproduce --out never --selection both)
basin_cli_test(infer_unknown_selection 2 "--selection: unknown value 'all'"
               infer --models none --cloud none.pcd --out g.json --selection all)
basin_cli_test(evaluate_unknown_selection 2 "--selection: unknown value 'x'"
               evaluate --models none --objects jug --out r.csv --selection x)
# The paper's selection is the default of every command that infers.
basin_cli_test(reproduce_default_selection 0 "--selection TEXT=across-types" reproduce --help)
basin_cli_test(infer_default_selection 0 "--selection TEXT=across-types" infer --help)
basin_cli_test(evaluate_default_selection 0 "--selection TEXT=across-types" evaluate --help)
basin_cli_test(bench_default_selection 0 "--selection TEXT=across-types" bench --help)
# The verification step is basin's default for the experiment commands (5), off for infer (0).
basin_cli_test(evaluate_default_verify 0 "--verify INT=5" evaluate --help)
basin_cli_test(reproduce_default_verify 0 "--verify INT=5" reproduce --help)
basin_cli_test(infer_default_verify 0 "--verify INT=0" infer --help)
# The size of the refinement's wrist errors (3 mm, 2 degrees).
basin_cli_test(reproduce_default_verify_error 0 "--verify-error FLOAT=0.003" reproduce --help)
basin_cli_test(reproduce_default_verify_error_deg 0 "--verify-error-deg FLOAT=2" reproduce --help)
# --reachable-search (a flag, off by default) on every command that infers.
foreach(cmd reproduce infer evaluate)
  basin_cli_test(${cmd}_reachable_search_flag 0 "--reachable-search +refuse every annealing step" ${cmd} --help)
endforeach()
# How a user mesh is read (--scale, --up, --density, --mass): checked before any file is read.
basin_cli_test(execute_negative_mass 2 "mass must be finite and >= 0"
               execute --grasp none.json --mesh none.obj --out t.json --mass -1)
basin_cli_test(evaluate_density_without_meshes 2 "evaluate: --density applies to --meshes only"
               evaluate --models none --objects jug --out r.csv --density 500)
basin_cli_test(bench_zero_density 2 "density must be finite and > 0"
               bench --models none --meshes none --out b --density 0)
# The error of execution (--wrist-error m, --wrist-error-deg): finite and >= 0, checked before any file is read.
basin_cli_test(evaluate_negative_wrist_error 2 "--wrist-error must be finite and >= 0"
               evaluate --models none --objects jug --out r.csv --wrist-error -0.001)
basin_cli_test(execute_negative_wrist_error 2 "--wrist-error must be finite and >= 0"
               execute --grasp none.json --object jug --out t.json --wrist-error -0.001)
# The verification step's K (--verify): >= 0, checked before any file is read.
basin_cli_test(evaluate_negative_verify 2 "--verify must be >= 0, got -2"
               evaluate --models none --objects jug --out r.csv --verify -2)
basin_cli_test(reproduce_nan_verify_error 2 "--verify-error must be finite and >= 0, got nan"
               reproduce --out never --verify-error nan)
basin_cli_test(evaluate_negative_verify_error_deg 2 "--verify-error-deg must be finite and >= 0, got -1"
               evaluate --models none --objects jug --out r.csv --verify-error-deg -1)
# The candidate audit's K (--audit): >= 0, not with --replay, checked before any file is read.
basin_cli_test(reproduce_default_audit 0 "--audit INT=0" reproduce --help)
basin_cli_test(reproduce_negative_audit 2 "--audit must be >= 0, got -1" reproduce --out never --audit -1)
basin_cli_test(reproduce_audit_with_replay 2 "--audit with --replay" reproduce --out never --audit 2 --replay never)
# The local refinement (--refine; on by default, 2 cm with two errors): its values are checked before the models are learned, on
# reproduce and on evaluate.
basin_cli_test(reproduce_default_refine 0 "--refine FLOAT=0[.]02 " reproduce --help)
basin_cli_test(evaluate_default_refine 0 "--refine FLOAT=0[.]02 " evaluate --help)
basin_cli_test(reproduce_default_refine_errors 0 "--refine-errors INT=2 " reproduce --help)
basin_cli_test(reproduce_negative_refine 2 "--refine must be" reproduce --out never --refine -0.01)
basin_cli_test(reproduce_nan_refine 2 "--refine must be" reproduce --out never --refine nan)
basin_cli_test(reproduce_negative_refine_errors 2 "--refine-errors must be >= 0, got -1"
               reproduce --out never --refine 0.01 --refine-errors -1)
basin_cli_test(evaluate_negative_refine 2 "--refine must be" evaluate --models never --objects jug --out never.csv --refine -1)
basin_cli_test(reproduce_nan_wrist_error_deg 2 "--wrist-error-deg must be finite and >= 0, got nan"
               reproduce --out never --wrist-error-deg nan)
# One name, one meaning: --seeds-per-type is the initial candidates per grasp type on every
# command that infers, with one default; bench's repetitions are --repetitions; no old name stays.
foreach(cmd infer evaluate bench reproduce)
  basin_cli_test(${cmd}_seeds_per_type 0 "--seeds-per-type INT=10000 +initial candidates per grasp type" ${cmd} --help)
endforeach()
basin_cli_test(infer_no_seeds 2 "--seeds" infer --models none --cloud none.pcd --out g.json --seeds 5)
basin_cli_test(evaluate_no_seeds 2 "--seeds" evaluate --models none --objects jug --out r.csv --seeds 5)
basin_cli_test(bench_no_seeds 2 "--seeds" bench --models none --objects jug --out b --seeds 5)
basin_cli_test(bench_repetitions 0 "--repetitions INT=5 " bench --help)
basin_cli_test(learn_contact_cutoff 0 "--contact-cutoff FLOAT=0.01 " learn --help)
basin_cli_test(features_feature_radius 0 "--feature-radius FLOAT=0.015 " features --help)
basin_cli_test(demonstrate_jobs 0 "--jobs INT=2 " demonstrate --help)
basin_cli_test(demonstrate_zero_jobs 2 "--jobs must be >= 1, got 0" demonstrate --out never --jobs 0)
# A mesh-import flag at its default without a mesh is no error (a written configuration holds
# every flag); set to another value, it still is.
basin_cli_test(evaluate_default_density_without_meshes 2 "--jobs must be >= 1"
               evaluate --models none --objects jug --out r.csv --density 1000 --scale 1 --jobs 0)
# --config FILE on every subcommand (src/cli/config.hpp): a bad file is one line naming the
# file and the key, exit 2; the effective configuration a run writes beside its outputs repeats
# the run (learn, sense, infer byte for byte; a small reproduce's rows but their wall times).
add_test(NAME cli.config_errors
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:basin> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/config-errors
          -P ${CMAKE_CURRENT_SOURCE_DIR}/config_errors.cmake)
set_tests_properties(cli.config_errors PROPERTIES LABELS cli)
add_test(NAME cli.config_repeats
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:basin> -DDEMOS=${PROJECT_SOURCE_DIR}/data/demos
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/config-repeats -P ${CMAKE_CURRENT_SOURCE_DIR}/config_repeats.cmake)
set_tests_properties(cli.config_repeats PROPERTIES LABELS cli TIMEOUT 1200)
