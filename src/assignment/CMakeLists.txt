# The one linear assignment solver (Hungarian), shared by tracking (data
# association) and eval (matching tracks to ground truth).
laflector_add_library(assignment SOURCES hungarian.cpp)
