sagmill_add_app(sag_sweep SOURCES sag_sweep.cpp DEPS sagmill::sweep sagmill_app_common)
# The Fig. 6/7 plots are drawn by scripts/plot_sweep.py (Debian's python3-matplotlib); the
# environment variable SAGMILL_PLOT_SWEEP points elsewhere.
target_compile_definitions(sag_sweep PRIVATE SAGMILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
