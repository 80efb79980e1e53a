add_library(aerofit_data INTERFACE)
add_library(aerofit::data ALIAS aerofit_data)
