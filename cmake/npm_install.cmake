# npm install of one package into a folder, for a test (run at build time):
# cmake -DNPM=... -DDIR=... -DPACKAGE=name@version -P npm_install.cmake
# A failed fetch is a warning, not a build failure: the test that needs the
# package then fails under CI=true and is skipped elsewhere.
file(MAKE_DIRECTORY ${DIR})
execute_process(COMMAND ${NPM} install --no-save --no-audit --no-fund --no-package-lock --silent ${PACKAGE}
                WORKING_DIRECTORY ${DIR} RESULT_VARIABLE rc ERROR_VARIABLE err TIMEOUT 300)
if(NOT rc EQUAL 0)
  string(STRIP "${err}" err)
  message(WARNING "motiondb: npm install ${PACKAGE} failed (${rc}): ${err}. The browser test fails under CI=true.")
endif()
