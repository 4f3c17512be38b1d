// The one source of each robopack_pch_<group> object library (cmake/RobopackBuildSpeed.cmake):
// the target exists only to build the precompiled header that the group's targets reuse.
