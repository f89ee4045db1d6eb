# Body-scheme area: local kinematic models between markers, structure search,
# life-long adaptation (the body_scheme paper). Paths relative to cpp/.
set(MYOCTL_BODYSCHEME_SOURCES
  src/bodyscheme/body_scheme.cpp
  src/bodyscheme/local_model.cpp
  src/bodyscheme/rigid_transform.cpp
  src/bodyscheme/spanning_tree.cpp
)
