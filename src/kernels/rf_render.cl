/* rf_render.cl: the one program a render builds: camera-sample sort, integrators (the Markov
   chains' kernels too), and the device-film baseline. */
#include "rf_film_device.cl"
#include "rf_lt.cl"
#include "rf_mlt.cl"
#include "rf_pt.cl"
#include "rf_sort.cl"
