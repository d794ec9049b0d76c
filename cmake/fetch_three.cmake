# Fetches three.js from npm for the web page of `motiondb serve` (run at build
# time by tools/serve/CMakeLists.txt): cmake -DNPM=... -DVERSION=... -DOUT=dir
# [-DTARBALL=three-x.tgz] -P fetch_three.cmake
#
# Writes OUT/three.module.js, three.core.js, OrbitControls.js (its import of
# 'three' made relative, so the page needs no import map) and LICENSE. When
# npm cannot fetch it, writes empty stand-ins and says so loudly: motiondb
# still builds, and its page shows that the 3D view is missing.
file(MAKE_DIRECTORY ${OUT}/pack)
set(files three.module.js three.core.js OrbitControls.js LICENSE)
set(tgz "${TARBALL}")
if(NOT tgz)
  execute_process(COMMAND ${NPM} pack three@${VERSION} --silent --no-fund --no-audit
                  WORKING_DIRECTORY ${OUT}/pack RESULT_VARIABLE rc OUTPUT_VARIABLE name ERROR_VARIABLE err
                  TIMEOUT 180)
  string(STRIP "${name}" name)
  if(rc EQUAL 0 AND EXISTS ${OUT}/pack/${name})
    set(tgz ${OUT}/pack/${name})
  else()
    string(STRIP "${err}" err)
    set(why "npm pack three@${VERSION} failed (${rc}): ${err}")
  endif()
endif()
if(tgz)
  file(ARCHIVE_EXTRACT INPUT ${tgz} DESTINATION ${OUT}/pack
       PATTERNS package/build/three.module.js package/build/three.core.js
                package/examples/jsm/controls/OrbitControls.js package/LICENSE)
  if(EXISTS ${OUT}/pack/package/build/three.core.js AND EXISTS ${OUT}/pack/package/examples/jsm/controls/OrbitControls.js)
    file(COPY_FILE ${OUT}/pack/package/build/three.module.js ${OUT}/three.module.js)
    file(COPY_FILE ${OUT}/pack/package/build/three.core.js ${OUT}/three.core.js)
    file(COPY_FILE ${OUT}/pack/package/LICENSE ${OUT}/LICENSE)
    file(READ ${OUT}/pack/package/examples/jsm/controls/OrbitControls.js controls)
    string(REPLACE "from 'three';" "from '../../three.module.js';" controls "${controls}")
    file(WRITE ${OUT}/OrbitControls.js "${controls}")
    file(WRITE ${OUT}/status "three.js ${VERSION} from npm\n")
    return()
  endif()
  set(why "${tgz} does not hold three.js's build/three.core.js and OrbitControls.js")
endif()
message(WARNING "motiondb serve: ${why}. The web page will have no 3D view; "
                "the browser test fails under CI=true. Re-run the build where the npm registry is reachable.")
foreach(f ${files})
  file(WRITE ${OUT}/${f} "")
endforeach()
file(WRITE ${OUT}/status "missing: ${why}\n")
