sidelaunch_module(NAME config DEPS tomlplusplus::tomlplusplus)
