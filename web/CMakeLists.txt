# The page's npm packages (web/package.json, locked): nipplejs, served to the page, and
# playwright-core, which drives headless Chromium in the browser test. Installed with `npm ci`
# into the build tree (build/web/node_modules), never copied into the repository; again only when
# the lockfile changes.
find_program(RB5_NPM npm)
set(RB5_WEB_MODULES ${CMAKE_BINARY_DIR}/web/node_modules)
if(RB5_NPM)
  set(stamp ${RB5_WEB_MODULES}/.package-lock.json)
  add_custom_command(OUTPUT ${stamp}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/package.json
            ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json ${CMAKE_BINARY_DIR}/web/
    # Offline, the build goes on without them (the page then lacks the joystick and the browser
    # test skips); the next build tries again.
    COMMAND sh -c "'${RB5_NPM}' ci --no-audit --no-fund --loglevel=error || echo 'rb5: npm ci failed: the station page has no joystick library; the browser test will skip'"
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/web
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
    COMMENT "npm ci: nipplejs and playwright-core into ${RB5_WEB_MODULES}")
  add_custom_target(rb5_station_web ALL DEPENDS ${stamp})
else()
  message(STATUS "npm not found: the station page has no joystick library and the browser test "
                 "is skipped (scripts/setup.sh installs npm)")
endif()
