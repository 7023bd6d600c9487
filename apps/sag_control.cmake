sagmill_add_app(sag_control SOURCES sag_control.cpp DEPS sagmill::control sagmill_app_common)
