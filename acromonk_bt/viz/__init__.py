"""What a run did, for people: rerun recordings (``recorder``) and matplotlib figures
(``figures``); both read the runner's ``TickLog`` and never steer the robot."""
