# Tests that need ParaView: pvpython (API), render (images vs committed baselines),
# clientserver (real pvserver on loopback) and mpi (2 ranks). All display tests share one
# Xvfb started by the xvfb_start fixture and stopped by PID by xvfb_stop.
find_program(BE_PVPYTHON pvpython REQUIRED)
find_program(BE_PVBATCH pvbatch REQUIRED)
find_program(BE_MPIEXEC mpiexec)
set(BE_PYTHON /usr/bin/python3) # Debian's python, with nibabel/DIPY (not the one on PATH)

set(be_state "${CMAKE_CURRENT_BINARY_DIR}/xvfb")
set(be_out "${CMAKE_CURRENT_BINARY_DIR}/output")
set(be_harness "${CMAKE_CURRENT_SOURCE_DIR}/harness")
set(be_py "${CMAKE_CURRENT_SOURCE_DIR}/Python")
set(be_env
  "BE_PLUGIN=${BE_PLUGIN_DIR}/BundleExplorer.so"
  "BE_BASELINE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/Baselines"
  "BE_OUTPUT_DIR=${be_out}"
  "BE_XML_DIR=${PROJECT_SOURCE_DIR}/ServerManager"
  "PYTHONPATH=${be_py}"
  "BE_MESH_CHECK=$<$<TARGET_EXISTS:mesh_check>:$<TARGET_FILE:mesh_check>>"
  "OMPI_ALLOW_RUN_AS_ROOT=1"
  "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
  "OMPI_MCA_rmaps_base_oversubscribe=1")

add_test(NAME xvfb_start COMMAND ${be_harness}/xvfb.sh start ${be_state})
set_tests_properties(xvfb_start PROPERTIES FIXTURES_SETUP xvfb LABELS "render;pvpython;clientserver;mpi")
add_test(NAME xvfb_stop COMMAND ${be_harness}/xvfb.sh stop ${be_state})
set_tests_properties(xvfb_stop PROPERTIES FIXTURES_CLEANUP xvfb LABELS "render;pvpython;clientserver;mpi")

# be_add_test(NAME label TIMEOUT seconds COMMAND ...): runs on the shared Xvfb.
function(be_add_test name label timeout)
  add_test(NAME ${name} COMMAND ${be_harness}/run.sh ${be_state} ${ARGN})
  set_tests_properties(${name} PROPERTIES
    LABELS ${label}
    TIMEOUT ${timeout}
    FIXTURES_REQUIRED xvfb
    RESOURCE_LOCK display # concurrent GL contexts on one Xvfb aborted a render test once
    ENVIRONMENT "${be_env}"
    WORKING_DIRECTORY ${be_py})
endfunction()

function(be_add_pvpython name label timeout script)
  be_add_test(${name} ${label} ${timeout} ${BE_PVPYTHON} --force-offscreen-rendering ${be_py}/${script} ${ARGN})
endfunction()

# --- pvpython: the public API ---------------------------------------------------------------
foreach(t plugin_proxies io_nibabel writers bad_input sh_dipy tracking tracking_interactive colormaps hardi_model)
  if(EXISTS ${be_py}/test_${t}.py)
    be_add_pvpython(pvpython_${t} pvpython 300 test_${t}.py)
  endif()
endforeach()

# --- pvpython: hull, distance coloring, bundle intersection (beGeometry) ----------------------
foreach(t hull hull_editing hull_inputs distance intersection)
  be_add_pvpython(pvpython_${t} pvpython 400 test_${t}.py)
endforeach()

# --- render: fixed window and camera, baselines in Testing/Baselines -------------------------
be_add_pvpython(render_phantom_builtin render 300 test_render.py builtin)
be_add_test(render_phantom_pvbatch render 300 ${BE_PVBATCH} --force-offscreen-rendering ${be_py}/test_render.py pvbatch)

# --- clientserver: pvserver on 127.0.0.1, plugin on both sides, server-side rendering --------
be_add_test(clientserver_render clientserver 300 ${be_harness}/clientserver.sh 1 ${be_py}/test_render.py clientserver)

# --- mpi: 2 ranks, distributed data and IceT compositing, equal to 1 rank ----------------------
if(BE_MPIEXEC)
  be_add_test(mpi_pvserver_render mpi 400 ${be_harness}/clientserver.sh 2 ${be_py}/test_render.py mpi)
  be_add_pvpython(tracking_reference mpi 300 test_tracking_reference.py)
  set_tests_properties(tracking_reference PROPERTIES FIXTURES_SETUP tracking_reference)
  be_add_test(mpi_pvbatch_tracking mpi 400 ${BE_MPIEXEC} --allow-run-as-root --oversubscribe -np 2
    ${BE_PVBATCH} --force-offscreen-rendering --symmetric ${be_py}/test_mpi_tracking.py)
  set_tests_properties(mpi_pvbatch_tracking PROPERTIES FIXTURES_REQUIRED "xvfb;tracking_reference")
  be_add_test(mpi_pvbatch_data mpi 400 ${BE_MPIEXEC} --allow-run-as-root --oversubscribe -np 2
    ${BE_PVBATCH} --force-offscreen-rendering --symmetric ${be_py}/test_mpi_data.py)
endif()

# --- streamtubes representation: API (pvpython), images in every run mode -------------------
be_add_pvpython(pvpython_streamtubes pvpython 400 test_streamtubes.py)
be_add_pvpython(render_streamtubes_builtin render 400 test_streamtubes_render.py builtin)
be_add_pvpython(render_streamtubes_depth render 300 test_streamtubes_depth.py)
be_add_test(render_streamtubes_pvbatch render 400 ${BE_PVBATCH} --force-offscreen-rendering
  ${be_py}/test_streamtubes_render.py pvbatch)
be_add_test(clientserver_streamtubes clientserver 400 ${be_harness}/clientserver.sh 1
  ${be_py}/test_streamtubes_render.py clientserver)
if(BE_MPIEXEC)
  be_add_test(mpi_pvserver_streamtubes mpi 500 ${be_harness}/clientserver.sh 2
    ${be_py}/test_streamtubes_render.py mpi)
endif()

# --- gui: the Qt client loads the plugin and uses its proxies ---------------------------------
find_program(BE_PARAVIEW paraview)
if(BE_PARAVIEW)
  be_add_test(gui_plugin pvpython 300 ${be_harness}/gui.sh ${be_py}/test_gui.py)
  be_add_test(gui_streamtubes render 300 ${be_harness}/gui.sh ${be_py}/test_gui_streamtubes.py)
endif()

# --- FiberTracking seed sphere in the Qt client (issue 4, "Interactive"): drag it (XTest),
# the tracking re-runs from the new centre, the HARDI model does not
if(BE_PARAVIEW)
  be_add_test(gui_seed_sphere render 120 ${be_harness}/gui_shot.sh
    ${be_py}/test_gui_seed_sphere.py ${be_out}/gui_seed_sphere_screen.png)
  set_tests_properties(gui_seed_sphere PROPERTIES ENVIRONMENT "${be_env};BE_GUI_NOCLICK=1")
endif()

# --- Fiber Hull representation (issue 7): one script, every way of running ParaView ----------
be_add_pvpython(pvpython_fiber_hull_properties pvpython 120 test_fiber_hull_properties.py)
be_add_pvpython(render_fiber_hull render 180 test_fiber_hull.py builtin)
be_add_test(render_fiber_hull_pvbatch render 180 ${BE_PVBATCH} --force-offscreen-rendering ${be_py}/test_fiber_hull.py pvbatch)
be_add_test(clientserver_fiber_hull clientserver 240 ${be_harness}/clientserver.sh 1 ${be_py}/test_fiber_hull.py clientserver)
if(BE_MPIEXEC)
  be_add_test(mpi_fiber_hull mpi 300 ${be_harness}/clientserver.sh 2 ${be_py}/test_fiber_hull.py mpi)
endif()
if(BE_PARAVIEW)
  # the Qt client with the Fiber Hull panel; the whole screen is saved for review
  be_add_test(gui_fiber_hull pvpython 180 ${be_harness}/gui_shot.sh ${be_py}/test_gui_fiber_hull.py ${be_out}/gui_fiber_hull_screen.png)
  set_tests_properties(gui_fiber_hull PROPERTIES ENVIRONMENT "${be_env};BE_GUI_SEARCH=plane")
  if(BE_WITH_QT)
    # the plugin's Qt glue: arm "Place Marker by Clicking on the Hull", click the hull (XTest;
    # the Qt widgets are reached through PyQt5), the marker lands on the surface under the cursor
    be_add_test(gui_hull_marker_click render 120 ${be_harness}/gui_shot.sh
      ${be_py}/test_gui_hull_marker_click.py ${be_out}/gui_hull_marker_click_screen.png)
    set_tests_properties(gui_hull_marker_click PROPERTIES ENVIRONMENT "${be_env};BE_GUI_NOCLICK=1")
    # ... with the client connected to a pvserver (server-side rendering, the pick on the server)
    be_add_test(gui_hull_marker_click_clientserver clientserver 150 ${be_harness}/gui_shot.sh
      ${be_py}/test_gui_hull_marker_click.py ${be_out}/gui_hull_marker_click_clientserver_screen.png)
    set_tests_properties(gui_hull_marker_click_clientserver PROPERTIES
      ENVIRONMENT "${be_env};BE_GUI_NOCLICK=1;BE_GUI_SERVER=1")
  endif()
endif()

# --- the demo and the figure examples (issue 8) ---------------------------------------------
# each examples/figN_*.py run standalone on the phantom; its images checked for the colors
# the figure must show
foreach(f fig1_streamtubes fig2_color_codings fig3_marker_cutaway fig4_view_center_cutaway
          fig5_view_vector_cutaway fig6_intersection fig7_plane fig9_distance_two_bundles)
  be_add_pvpython(example_${f} render 120 test_example.py ${f})
endforeach()
# scripts/demo.py end to end, then its state file reopened with LoadState and rendered
be_add_test(demo_phantom render 300 ${be_py}/test_demo.sh ${be_out}/demo)
set_tests_properties(demo_phantom PROPERTIES FIXTURES_SETUP demo_out)
if(BE_PARAVIEW)
  # ... and in the Qt client: paraview --state=... as a user opens it (screenshot vs the demo's
  # Figure 7), then LoadState inside paraview --script (pipeline, representations, render)
  be_add_test(gui_demo_state render 180 ${be_harness}/gui_state.sh ${be_out}/demo/bundleexplorer.pvsm
    ${be_out}/demo/fig7_plane.png ${be_out}/gui_demo_state_screen.png ${be_py}/test_gui_demo_state.py)
  set_tests_properties(gui_demo_state PROPERTIES FIXTURES_REQUIRED "xvfb;demo_out"
    ENVIRONMENT "${be_env};PV_PLUGIN_PATH=${BE_PLUGIN_DIR};BE_DEMO_DIR=${be_out}/demo")
endif()
# the same against a pvserver (scripts/demo.sh --server)
be_add_test(clientserver_demo clientserver 300 ${be_py}/test_demo.sh ${be_out}/demo_server --server)
# the real-data recipe on a DIPY-simulated DWI (NIfTI + bvals/bvecs)
be_add_pvpython(example_real_data_dipy render 180 test_real_data.py ${BE_PYTHON} dwi)
# ... and from DIPY's own SH fit of it (SHImageReader, descoteaux07 basis)
be_add_pvpython(example_real_data_dipy_sh render 180 test_real_data.py ${BE_PYTHON} sh)
# ... from an MRtrix3 FOD (mrconvert -fslgrad, dwi2response fa, dwi2fod csd) of an oblique,
# det < 0 copy, and from tractograms written by MRtrix tckgen (.tck) and DIPY/nibabel (.trk)
be_add_pvpython(example_real_data_mrtrix_fod render 180 test_real_data.py ${BE_PYTHON} fod)
be_add_pvpython(example_real_data_tracts render 180 test_real_data.py ${BE_PYTHON} tracts)
set_tests_properties(example_real_data_mrtrix_fod example_real_data_tracts PROPERTIES SKIP_RETURN_CODE 77)

# --- tracking scores against MRtrix3 SD_STREAM and DIPY (45 degrees, SNR 25; skipped without them)
be_add_pvpython(tracking_scores_peers pvpython 300 check_tracking_scores.py --sources phantom --snrs 25 --angles 45 --seeds 300 --check)
set_tests_properties(tracking_scores_peers PROPERTIES SKIP_RETURN_CODE 77)

# --- every benchmark through the one runner (issue 8), tiny sizes: the runner and each
# benchmark's --json still work and the table has every row with numbers (not measurements)
be_add_test(bench_all_quick pvpython 180 ${BE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/Benchmarks/run_all.py --quick
  --build ${PROJECT_BINARY_DIR} --out ${be_out}/bench_quick --tmpdir ${be_out}/bench_quick/data)
