headway_add_library(survey
  SOURCES src/outline.cpp src/profile.cpp src/sheet.cpp
  DEPENDS headway::core
  PRIVATE_DEPENDS fmt::fmt)
