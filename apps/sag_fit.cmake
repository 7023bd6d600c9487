sagmill_add_app(sag_fit SOURCES sag_fit.cpp DEPS sagmill::rsm sagmill_app_common)
