# ctest "examples: the example head configuration is plain YAML ...": PyYAML reads
# examples/config/head.yml with the keys head_config.hpp documents, writes it back with other
# ports (yaml.safe_dump: its own quoting and flow style), and head_bringup reads that file: it
# gets past the configuration to the bring-up, which fails at the port that does not exist
# (exit 1, the port named). -DPROGRAM, -DPYTHON, -DCONFIG, -DWORK.
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
include(${CMAKE_CURRENT_LIST_DIR}/../cmake/check_helpers.cmake)

run(0 "${PYTHON}" -c "
import sys, yaml
config = yaml.safe_load(open(sys.argv[1]))
assert config['format'] == 'activesense-head' and config['format_version'] == 1, config
for key in ('baseline_m', 'tilt_min_deg', 'tilt_max_deg', 'vergence_min_deg', 'vergence_max_deg'):
    assert isinstance(config[key], (int, float)), key
assert config['tilt']['device'] == 'ptu' and config['vergence_left']['device'] == 'dynamixel', config
config['ptu']['port'] = sys.argv[2] + '/no_ptu_here'
config['dynamixel']['port'] = sys.argv[2] + '/no_dynamixel_here'
yaml.safe_dump(config, open(sys.argv[2] + '/head.yml', 'w'))
" "${CONFIG}" "${WORK}")
run(1 "${PROGRAM}" "${WORK}/head.yml")
require_in("${err}" "bring-up failed")
require_in("${err}" "no_ptu_here")
