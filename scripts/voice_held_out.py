"""The phrases and voices of the held-out voice sets unseen2 ... unseen14.

Each set is written before the mechanism it measures is changed, so it holds voice/variant
pairs, rates and pitches, chatter and amendment phrasings used in none of the sets before it.
``make_voice_audio.py`` speaks them; amendments are graded against the plan of
``adverbnav.voice.grading.BASE_INSTRUCTION`` (the robot on its asphalt leg at 3.0 m/s).
"""

# The second held-out set: voice/variant pairs, rates and pitches used in neither set above.
UNSEEN2_VOICES = (
    ("en-gb-x-gbclan+f5", 135, 60),
    ("en-us+m7", 205, 42),
    ("en-029+klatt4", 165, 30),
    ("en-gb-scotland+m6", 180, 58),
    ("en-us-nyc+Mike", 155, 48),
    ("en-gb-x-rp+edward", 195, 38),
    ("en-gb-x-gbcwmd+m5", 145, 75),
    ("en-gb+Annie", 210, 62),
)
UNSEEN2_STOPS = [("stop", i) for i in range(8)] + [
    (w, (i * 5 + k + 2) % 8) for k, w in enumerate(("halt", "wait", "whoa")) for i in range(4)
]
UNSEEN2_RESUMES = [
    (w, (i + 5) % 8)
    for i, w in enumerate(("keep going", "carry on", "go ahead", "continue", "resume", "go on"))
]
UNSEEN2_CONFIRMS = ["yes", "yes please", "yes", "yeah", "yes", "yes please", "yes", "yeah"]
UNSEEN2_AMENDMENTS = [
    ("slow down please", {"kind": "speed", "speed_max": 2.9}),
    ("a little bit slower", {"kind": "speed", "speed_max": 2.9}),
    ("reduce your speed", {"kind": "speed", "speed_max": 2.9}),
    ("half speed now please", {"kind": "speed", "speed": 1.5}),
    ("go really slowly", {"kind": "speed", "speed_max": 1.5}),
    ("slow it down a little", {"kind": "speed", "speed_max": 2.9}),
    ("drive at two and a half metres per second", {"kind": "speed", "speed": 2.5}),
    ("go at one and a half metres per second", {"kind": "speed", "speed": 1.5}),
    ("a touch faster", {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0}),
    ("go faster please", {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0}),
    ("speed up now", {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0}),
    ("take the grass instead", {"kind": "terrain", "terrain": "grass"}),
    ("switch to the sandy road", {"kind": "terrain", "terrain": "sandy road"}),
    ("drive along the concrete path", {"kind": "terrain", "terrain": "concrete path"}),
    ("get back on the asphalt road", {"kind": "terrain", "terrain": "asphalt road"}),
    ("stay away from the gravel", {"kind": "terrain", "avoid": "gravel"}),
    ("don't drive on the grass", {"kind": "terrain", "avoid": "grass"}),
    ("avoid the mud", {"kind": "terrain", "avoid": "mud"}),
    ("stop at the red cone", {"kind": "landmark", "stop_at": "red cone"}),
    ("stop next to the white truck", {"kind": "landmark", "stop_at": "white truck"}),
    ("park at the wooden shed", {"kind": "landmark", "stop_at": "wooden shed"}),
    (
        "take the left path at the fork",
        {"kind": "landmark", "then_terrain": "path", "turn": "left", "at": "fork"},
    ),
    (
        "after the gate take the grass",
        {"kind": "landmark", "then_terrain": "grass", "at": "gate"},
    ),
    (
        "at the big rock take the dirt road",
        {"kind": "landmark", "then_terrain": "dirt road", "at": "big rock"},
    ),
    (
        "new plan: drive slowly on the gravel road until the red barn",
        {"kind": "instruction", "terrain": "gravel road", "speed": 1.5, "stop_at": "red barn"},
    ),
    (
        "follow the dirt road until you reach the tall tree",
        {"kind": "instruction", "terrain": "dirt road", "stop_at": "tall tree"},
    ),
    (
        "change of plan, take the concrete path to the green gate",
        {"kind": "instruction", "terrain": "concrete path", "stop_at": "green gate"},
    ),
    ("forget that", {"kind": "cancel"}),
    ("no, cancel that", {"kind": "cancel"}),
    ("I like the colour of that house", {"kind": "rejected"}),
]
UNSEEN2_CHATTER = [
    "Whoever wins the race gets a cup of tea.",
    "Her stopwatch showed eleven seconds flat.",
    "The waiter forgot our order twice.",
    "We had to wade across the shallow river.",
    "The go-kart track opens at nine on Saturdays.",
    "Which continent has the most islands?",
    "Hold still while I take the photo.",
    "Wow, what a tall building that is.",
    "The top shelf is full of old books.",
    "We waited an hour for the last bus.",
]


# The third held-out set: voice/variant pairs, rates and pitches used in none of the sets above.
UNSEEN3_VOICES = (
    ("en-us+Steph", 172, 52),
    ("en-gb+Zac", 188, 33),
    ("en-gb-x-rp+Belinda", 148, 68),
    ("en-029+Gene", 158, 44),
    ("en-gb-scotland+klatt2", 168, 57),
    ("en-us-nyc+Jacky", 198, 46),
    ("en-gb-x-gbclan+Lee", 178, 36),
    ("en-gb-x-gbcwmd+Michael", 142, 64),
)
UNSEEN3_STOPS = [("stop", i) for i in range(8)] + [
    (w, (i * 3 + k + 5) % 8) for k, w in enumerate(("halt", "wait", "whoa")) for i in range(4)
]
UNSEEN3_RESUMES = [
    (w, (i + 2) % 8)
    for i, w in enumerate(("okay, carry on", "go ahead", "keep going", "continue", "go", "resume"))
]
UNSEEN3_CONFIRMS = ["yes", "yep", "yes please", "yeah", "yes, do it", "correct", "yes", "okay, yes"]
UNSEEN3_AMENDMENTS = [
    ("ease off a bit", {"kind": "speed", "speed_max": 2.9}),
    ("not so fast", {"kind": "speed", "speed_max": 2.9}),
    ("can you slow it down", {"kind": "speed", "speed_max": 2.9}),
    ("take it easy, slow down", {"kind": "speed", "speed_max": 2.9}),
    ("slow right down", {"kind": "speed", "speed_max": 2.0}),
    ("go at half the speed", {"kind": "speed", "speed": 1.5}),
    ("keep it to one metre a second", {"kind": "speed", "speed": 1.0}),
    ("nice and slow now", {"kind": "speed", "speed_max": 1.5}),
    ("pick up the pace", {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0}),
    ("you can go a bit quicker", {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0}),
    ("hurry up a little", {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0}),
    ("go onto the gravel road", {"kind": "terrain", "terrain": "gravel road"}),
    ("move over to the dirt road", {"kind": "terrain", "terrain": "dirt road"}),
    ("I'd rather you took the sandy road", {"kind": "terrain", "terrain": "sandy road"}),
    ("head for the concrete path", {"kind": "terrain", "terrain": "concrete path"}),
    ("keep clear of the sand", {"kind": "terrain", "avoid": "sand"}),
    ("don't go on the mud", {"kind": "terrain", "avoid": "mud"}),
    ("steer clear of the grass", {"kind": "terrain", "avoid": "grass"}),
    ("stop next to the blue van", {"kind": "landmark", "stop_at": "blue van"}),
    ("pull up beside the water tower", {"kind": "landmark", "stop_at": "water tower"}),
    ("stop by the old windmill", {"kind": "landmark", "stop_at": "old windmill"}),
    (
        "at the fork, take the road on the right",
        {"kind": "landmark", "then_terrain": "road", "turn": "right", "at": "fork"},
    ),
    (
        "when you get to the bridge take the gravel road",
        {"kind": "landmark", "then_terrain": "gravel road", "at": "bridge"},
    ),
    (
        "once you pass the red barn switch to the dirt road",
        {"kind": "landmark", "then_terrain": "dirt road", "at": "red barn"},
    ),
    (
        "forget the old plan, drive slowly on the sandy road until the blue tent",
        {"kind": "instruction", "terrain": "sandy road", "speed": 1.5, "stop_at": "blue tent"},
    ),
    (
        "let's follow the grass to the big tree",
        {"kind": "instruction", "terrain": "grass", "stop_at": "big tree"},
    ),
    (
        "new route: take the gravel road slowly and stop at the gate",
        {"kind": "instruction", "terrain": "gravel road", "speed": 1.5, "stop_at": "gate"},
    ),
    ("actually, undo the last change", {"kind": "cancel"}),
    ("ignore what I just said", {"kind": "cancel"}),
    ("is that a rabbit over there", {"kind": "rejected"}),
]
UNSEEN3_CHATTER = [
    "The kids love to stomp in the puddles after rain.",
    "It was nobody's fault that the vase broke.",
    "The pole vault final starts after lunch.",
    "Put a whole lemon in the pot with the chicken.",
    "We woke up early to watch the sunrise.",
    "The wafer biscuits are in the blue tin.",
    "Stuff your bag with warm socks and a scarf.",
    "The goat climbed onto the rocky ledge.",
    "A continuous beeping came from the kitchen.",
    "Weighing the flour takes longer than you think.",
]


# The fourth held-out set: voice/variant pairs, rates and pitches used in none of the sets above.
# espeak-ng takes a variant by its file name; "en-gb+variant" ignores it, so British English
# with a variant is "en+variant".
UNSEEN4_VOICES = (
    ("en-us+Alicia", 162, 54),
    ("en-gb-x-rp+Andrea", 183, 39),
    ("en-029+max", 152, 61),
    ("en-gb-scotland+robert", 176, 47),
    ("en-us-nyc+anika", 192, 66),
    ("en-gb-x-gbclan+paul", 138, 43),
    ("en-gb-x-gbcwmd+linda", 202, 56),
    ("en+david", 146, 31),
)
UNSEEN4_STOPS = [("stop", i) for i in range(8)] + [
    (w, (i * 7 + k + 1) % 8) for k, w in enumerate(("halt", "wait", "whoa")) for i in range(4)
]
UNSEEN4_RESUMES = [
    (w, (i + 6) % 8)
    for i, w in enumerate(
        ("alright, carry on", "you can go now", "continue please", "keep on going", "on you go",
         "carry on driving")
    )
]  # fmt: skip
UNSEEN4_CONFIRMS = [
    "yes", "yeah", "yes, that's right", "yep, do it", "sure, yes", "yes please", "yes, confirm",
    "yup",
]  # fmt: skip
UNSEEN4_AMENDMENTS = [
    ("could you drop the speed a little", {"kind": "speed", "speed_max": 2.9}),
    ("too fast, slow down", {"kind": "speed", "speed_max": 2.9}),
    ("take it a bit slower", {"kind": "speed", "speed_max": 2.9}),
    ("bring it down to two metres per second", {"kind": "speed", "speed": 2.0}),
    ("slow down a lot", {"kind": "speed", "speed_max": 2.0}),
    ("crawl along very slowly", {"kind": "speed", "speed": 0.75}),
    ("one and a half metres a second please", {"kind": "speed", "speed": 1.5}),
    ("you can speed up now", {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0}),
    ("a bit more speed please", {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0}),
    ("go at four metres per second", {"kind": "speed", "speed": 4.0}),
    ("not too quick now", {"kind": "speed", "speed_max": 2.9}),
    ("get onto the dirt road", {"kind": "terrain", "terrain": "dirt road"}),
    ("use the sandy road instead", {"kind": "terrain", "terrain": "sandy road"}),
    ("I want you on the concrete path", {"kind": "terrain", "terrain": "concrete path"}),
    ("back onto the gravel road please", {"kind": "terrain", "terrain": "gravel road"}),
    ("keep out of the mud", {"kind": "terrain", "avoid": "mud"}),
    ("no driving on the sand", {"kind": "terrain", "avoid": "sand"}),
    ("keep the wheels off the grass", {"kind": "terrain", "avoid": "grass"}),
    ("pull over at the yellow tent", {"kind": "landmark", "stop_at": "yellow tent"}),
    ("come to a stop at the green barn", {"kind": "landmark", "stop_at": "green barn"}),
    ("park in front of the white house", {"kind": "landmark", "stop_at": "white house"}),
    (
        "when the road forks, take the left one",
        {"kind": "landmark", "then_terrain": "road", "turn": "left", "at": "fork"},
    ),
    (
        "turn right onto the dirt road at the fork",
        {"kind": "landmark", "then_terrain": "dirt road", "turn": "right", "at": "fork"},
    ),
    (
        "after the water tower, switch over to the grass",
        {"kind": "landmark", "then_terrain": "grass", "at": "water tower"},
    ),
    (
        "start over: drive on the gravel road at two metres per second until the red cone",
        {"kind": "instruction", "terrain": "gravel road", "speed": 2.0, "stop_at": "red cone"},
    ),
    (
        "scrap the plan and take the dirt road slowly to the old bridge",
        {"kind": "instruction", "terrain": "dirt road", "speed": 1.5, "stop_at": "old bridge"},
    ),
    (
        "different plan, follow the sandy road until you see the blue tent",
        {"kind": "instruction", "terrain": "sandy road", "stop_at": "blue tent"},
    ),
    ("no, take that back", {"kind": "cancel"}),
    ("put it back the way it was", {"kind": "cancel"}),
    ("look at that bird on the fence", {"kind": "rejected"}),
]
UNSEEN4_CHATTER = [
    "A stoat ran across the lane in front of us.",
    "The old stove in the cabin kept us warm all night.",
    "The asphalt on this street was laid last spring.",
    "He added a spoonful of malt to the bread dough.",
    "Try not to waste the paint, we need it tomorrow.",
    "Walter fixed the gutter on the garden shed.",
    "She wore a woollen hat with a bright red bobble.",
    "Wok fried noodles are my favourite dinner.",
    "The ghost story kept the children up all night.",
    "The carrots in the garden are nearly ready to pull.",
]


# The fifth held-out set (written 2026-12-23, before any change it measures): voice/variant
# pairs, rates and pitches used in none of the sets above.
UNSEEN5_VOICES = (
    ("en-us+john", 170, 49),
    ("en-gb-x-rp+m8", 187, 41),
    ("en-029+shelby", 156, 59),
    ("en-gb-scotland+travis", 174, 35),
    ("en-us-nyc+norbert", 196, 53),
    ("en-gb-x-gbclan+caleb", 143, 62),
    ("en-gb-x-gbcwmd+aunty", 181, 45),
    ("en+benjamin", 160, 67),
)
UNSEEN5_STOPS = [("stop", i) for i in range(8)] + [
    (w, (i * 5 + k + 3) % 8) for k, w in enumerate(("halt", "wait", "whoa")) for i in range(4)
]
UNSEEN5_RESUMES = [
    (w, (i + 3) % 8)
    for i, w in enumerate(
        ("okay, go", "right, carry on then", "continue driving", "let's go", "carry on please",
         "go again")
    )
]  # fmt: skip
UNSEEN5_CONFIRMS = [
    "yes", "yes it is", "that's right", "yes, that's correct", "yeah", "yes sir", "right, yes",
    "yes, go with that",
]  # fmt: skip
UNSEEN5_AMENDMENTS = [
    ("slow down a touch", {"kind": "speed", "speed_max": 2.9}),
    ("let's go a little slower", {"kind": "speed", "speed_max": 2.9}),
    ("you're going too fast", {"kind": "speed", "speed_max": 2.9}),
    ("drop to half speed", {"kind": "speed", "speed": 1.5}),
    ("go very slowly now", {"kind": "speed", "speed_max": 1.5}),
    ("two metres a second please", {"kind": "speed", "speed": 2.0}),
    ("hold it at one metre per second", {"kind": "speed", "speed": 1.0}),
    ("quicker please", {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0}),
    ("step on it a little", {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0}),
    ("go a bit faster now", {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0}),
    ("easy now, slower", {"kind": "speed", "speed_max": 2.9}),
    ("take the dirt road now", {"kind": "terrain", "terrain": "dirt road"}),
    ("let's go on the grass", {"kind": "terrain", "terrain": "grass"}),
    ("drive on the gravel road instead", {"kind": "terrain", "terrain": "gravel road"}),
    ("move onto the concrete path", {"kind": "terrain", "terrain": "concrete path"}),
    ("don't touch the mud", {"kind": "terrain", "avoid": "mud"}),
    ("keep off the sand please", {"kind": "terrain", "avoid": "sand"}),
    ("avoid driving on the gravel", {"kind": "terrain", "avoid": "gravel"}),
    ("stop when you reach the orange cone", {"kind": "landmark", "stop_at": "orange cone"}),
    ("park next to the grey van", {"kind": "landmark", "stop_at": "grey van"}),
    ("finish at the wooden gate", {"kind": "landmark", "stop_at": "wooden gate"}),
    (
        "at the fork go left onto the gravel road",
        {"kind": "landmark", "then_terrain": "gravel road", "turn": "left", "at": "fork"},
    ),
    (
        "past the big tree, take the sandy road",
        {"kind": "landmark", "then_terrain": "sandy road", "at": "big tree"},
    ),
    (
        "when you see the red barn, get on the grass",
        {"kind": "landmark", "then_terrain": "grass", "at": "red barn"},
    ),
    (
        "new instructions: take the grass slowly until the yellow tent",
        {"kind": "instruction", "terrain": "grass", "speed": 1.5, "stop_at": "yellow tent"},
    ),
    (
        "forget all that, drive on the concrete path to the water tower",
        {"kind": "instruction", "terrain": "concrete path", "stop_at": "water tower"},
    ),
    (
        "let's do something else, follow the gravel road until the gate",
        {"kind": "instruction", "terrain": "gravel road", "stop_at": "gate"},
    ),
    ("never mind, undo that", {"kind": "cancel"}),
    ("scratch that", {"kind": "cancel"}),
    ("what time is it", {"kind": "rejected"}),
]
UNSEEN5_CHATTER = [
    "The bottle needs a new cork stopper.",
    "The hall was decorated for the winter party.",
    "A gopher popped its head out of the hole.",
    "We ate waffles at the harbour cafe.",
    "Those stoplights change far too slowly.",
    "Halibut is on the menu tonight.",
    "The weight of the box surprised everyone.",
    "The golfer missed an easy putt on the last hole.",
    "Her whole family came to the wedding.",
    "It was a woeful result for the home team.",
]


# The sixth held-out set (written 2026-12-23/24, before any change it measures). Its phrases
# were written blind by a helper session that was shown the plan and the expectation format
# but not the parser, its tests or the other sets; the lead only spelt "2.5 m/s" as it is said
# ("2.5 metres per second"). Voice/variant pairs, rates and pitches are used in no set above.
UNSEEN6_VOICES = (
    ("en-us+grandpa", 166, 51),
    ("en-gb-x-rp+iven2", 179, 38),
    ("en-029+steph2", 151, 63),
    ("en-gb-scotland+Alex", 189, 43),
    ("en-us-nyc+quincy", 171, 58),
    ("en-gb-x-gbclan+antonio", 157, 37),
    ("en-gb-x-gbcwmd+rob", 197, 61),
    ("en+Hugo", 147, 47),
)
UNSEEN6_STOPS = [
    ("stop", 0),
    ("stop", 1),
    ("stop", 2),
    ("stop", 3),
    ("stop", 4),
    ("stop", 5),
    ("stop", 6),
    ("stop", 7),
    ("halt", 0),
    ("halt", 2),
    ("halt", 4),
    ("halt", 6),
    ("wait", 1),
    ("wait", 3),
    ("wait", 5),
    ("wait", 7),
    ("whoa", 0),
    ("whoa", 3),
    ("whoa", 5),
    ("whoa", 6),
]

UNSEEN6_RESUMES = [
    ("okay, go ahead", 1),
    ("right, carry on then", 2),
    ("you can continue now", 3),
    ("all clear, go", 4),
    ("fine, continue please", 6),
    ("okay you're good to go", 7),
]

UNSEEN6_CONFIRMS = [
    "yes",
    "yeah",
    "yep, that's right",
    "correct",
    "that's it",
    "yes please",
    "uh huh, exactly",
    "affirmative",
]

UNSEEN6_AMENDMENTS = [
    # speed (11)
    ("okay, slow down a bit", {"kind": "speed", "speed_max": 2.9}),
    ("could you go a little slower please", {"kind": "speed", "speed_max": 2.9}),
    ("hey, too quick, take it slower", {"kind": "speed", "speed_max": 2.9}),
    ("speed up a bit", {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0}),
    (
        "you can go a touch faster if you like",
        {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0},
    ),
    ("do two meters per second from here", {"kind": "speed", "speed": 2.0}),
    ("um, drop to 2.5 metres per second", {"kind": "speed", "speed": 2.5}),
    ("half speed for now, please", {"kind": "speed", "speed": 1.5}),
    ("really slowly through here, okay?", {"kind": "speed", "speed_max": 1.5}),
    ("just crawl along this bit", {"kind": "speed", "speed_max": 1.5}),
    ("bump it up to 3.5 metres a second", {"kind": "speed", "speed": 3.5}),
    # terrain (7)
    ("take the gravel road now instead", {"kind": "terrain", "terrain": "gravel road"}),
    ("hey, switch over to the sandy road", {"kind": "terrain", "terrain": "sandy road"}),
    ("stay on the grass if you can", {"kind": "terrain", "terrain": "grass"}),
    ("um, hop onto the concrete path please", {"kind": "terrain", "terrain": "concrete path"}),
    ("keep off the mud", {"kind": "terrain", "avoid": "mud"}),
    ("please avoid the tall grass", {"kind": "terrain", "avoid": "tall grass"}),
    ("don't drive through the water, okay", {"kind": "terrain", "avoid": "water"}),
    # landmark (6)
    ("okay, stop when you reach the water tower", {"kind": "landmark", "stop_at": "water tower"}),
    ("pull up next to the red barn, please", {"kind": "landmark", "stop_at": "red barn"}),
    ("park by the green tractor", {"kind": "landmark", "stop_at": "green tractor"}),
    (
        "when you get to the old oak tree, take the dirt road",
        {"kind": "landmark", "at": "old oak tree", "then_terrain": "dirt road"},
    ),
    (
        "at the fork, go left onto the gravel road",
        {"kind": "landmark", "at": "fork", "then_terrain": "gravel road", "turn": "left"},
    ),
    (
        "turn right onto the grass at the wooden fence",
        {"kind": "landmark", "at": "wooden fence", "then_terrain": "grass", "turn": "right"},
    ),
    # whole new instruction (3)
    (
        "forget the car, follow the dirt road to the windmill",
        {"kind": "instruction", "terrain": "dirt road", "stop_at": "windmill"},
    ),
    (
        "change of plan, drive slowly on the grass until the scarecrow",
        {"kind": "instruction", "terrain": "grass", "stop_at": "scarecrow", "speed": 1.5},
    ),
    (
        "new route: take the concrete path and stop at the tool shed",
        {"kind": "instruction", "terrain": "concrete path", "stop_at": "tool shed"},
    ),
    # cancel (2)
    ("oops, undo that last change", {"kind": "cancel"}),
    ("scratch that, ignore what I just said", {"kind": "cancel"}),
    # rejected (1)
    ("did anyone remember to bring the sunscreen?", {"kind": "rejected"}),
]

UNSEEN6_CHATTER = [
    "Did you see the shop by the station sells cheap batteries?",
    "Hal said the spare tyres are in the back of the van.",
    "Pass me the salt, these chips are really bland.",
    "Close the gate behind you or the sheep get out.",
    "Noah left his jacket on the bench again.",
    "We scored a goal in the last minute on Sunday.",
    "Carrie, on Monday can you book the big van?",
    "I'll meet you at eight by the greenhouse.",
    "I replaced that sensor two weeks ago.",
    "We're running low on stock of zip ties.",
]

# unseen7: phrases written blind on 2026-12-24 by a helper who did not see the parser.
UNSEEN7_VOICES = (
    ("en-us+adam", 163, 44),
    ("en-gb-x-rp+Denis", 185, 55),
    ("en-029+ed", 149, 40),
    ("en-gb-scotland+edward2", 176, 60),
    ("en-us-nyc+gustave", 158, 36),
    ("en-gb-x-gbclan+iven3", 194, 50),
    ("en-gb-x-gbcwmd+steph3", 168, 66),
    ("en+michel", 141, 42),
)

UNSEEN7_STOPS = [
    ("stop", 0),
    ("stop", 1),
    ("stop", 2),
    ("stop", 3),
    ("stop", 4),
    ("stop", 5),
    ("stop", 6),
    ("stop", 7),
    ("halt", 0),
    ("halt", 2),
    ("halt", 4),
    ("halt", 6),
    ("wait", 1),
    ("wait", 3),
    ("wait", 5),
    ("wait", 7),
    ("whoa", 0),
    ("whoa", 3),
    ("whoa", 5),
    ("whoa", 6),
]

UNSEEN7_RESUMES = [
    ("okay, carry on", 0),
    ("fine, continue", 2),
    ("you can go now", 3),
    ("right, off you go", 4),
    ("continue please", 5),
    ("all clear, go ahead", 7),
]

UNSEEN7_CONFIRMS = [
    "yes",
    "yeah, that's right",
    "yep",
    "correct",
    "exactly",
    "uh huh, yes",
    "that's it",
    "sure, yes please",
]

UNSEEN7_AMENDMENTS = [
    ("slow down a bit", {"kind": "speed", "speed_max": 2.9}),
    ("hey, ease off, you're going too fast", {"kind": "speed", "speed_max": 2.9}),
    ("could you pick up the pace a little?", {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0}),
    ("a bit faster please", {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0}),
    ("okay, do two metres per second", {"kind": "speed", "speed": 2.0}),
    ("um, make it 1 m/s", {"kind": "speed", "speed": 1.0}),
    ("half speed from here", {"kind": "speed", "speed": 1.5}),
    ("crawl, there are kids around", {"kind": "speed", "speed_max": 1.5}),
    ("take it very slowly now", {"kind": "speed", "speed_max": 1.5}),
    ("drop to 2.5 meters a second", {"kind": "speed", "speed": 2.5}),
    (
        "speed up slightly, we're falling behind",
        {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0},
    ),
    ("switch to the gravel road now", {"kind": "terrain", "terrain": "gravel road"}),
    ("hop onto the grass, the road's busy", {"kind": "terrain", "terrain": "grass"}),
    ("keep off the mud please", {"kind": "terrain", "avoid": "mud"}),
    ("um, use the dirt road instead", {"kind": "terrain", "terrain": "dirt road"}),
    ("stay out of the water", {"kind": "terrain", "avoid": "water"}),
    ("get on the concrete path", {"kind": "terrain", "terrain": "concrete path"}),
    (
        "avoid the tall grass, there might be rocks in it",
        {"kind": "terrain", "avoid": "tall grass"},
    ),
    ("stop at the red barn", {"kind": "landmark", "stop_at": "red barn"}),
    (
        "when you reach the water tower, pull up there",
        {"kind": "landmark", "stop_at": "water tower"},
    ),
    (
        "at the big rock, take the dirt road",
        {"kind": "landmark", "at": "big rock", "then_terrain": "dirt road"},
    ),
    (
        "hey, at the fork turn left onto the gravel road",
        {"kind": "landmark", "at": "fork", "then_terrain": "gravel road", "turn": "left"},
    ),
    ("park next to the blue tent", {"kind": "landmark", "stop_at": "blue tent"}),
    (
        "at the old windmill, go right onto the sandy road",
        {"kind": "landmark", "at": "old windmill", "then_terrain": "sandy road", "turn": "right"},
    ),
    (
        "new plan: take the grass to the yellow tent, slowly",
        {"kind": "instruction", "terrain": "grass", "stop_at": "yellow tent", "speed": 1.5},
    ),
    (
        "forget all that, follow the dirt road until the pump house",
        {"kind": "instruction", "terrain": "dirt road", "stop_at": "pump house"},
    ),
    (
        "okay, change of plan, drive on the sand to the white van",
        {"kind": "instruction", "terrain": "sand", "stop_at": "white van"},
    ),
    ("please undo that", {"kind": "cancel"}),
    ("actually no, scratch that last change", {"kind": "cancel"}),
    ("the battery on my phone is nearly dead", {"kind": "rejected"}),
]

UNSEEN7_CHATTER = [
    "Did you remember to pack the Gouda for lunch?",
    "The drone is sitting atop the van again.",
    "Holt said the soil samples were hauled back yesterday.",
    "I weighed the battery pack, it's twelve kilos.",
    "Woe betide anyone who forgets the spare tyre.",
    "The logo on the new jackets is printed upside down.",
    "That carrion bird has been circling all morning.",
    "The cargo net on the quad is torn again.",
    "Check the continuity on that cable before lunch.",
    "The hoe is leaning against the fence post.",
]


# unseen8: phrases written blind on 2026-12-24 by a helper who did not see the parser.
UNSEEN8_VOICES = (
    ("en-us+victor", 170, 46),
    ("en-gb-x-rp+sandro", 152, 52),
    ("en-029+Marco", 181, 38),
    ("en-gb-scotland+f3", 160, 64),
    ("en-us-nyc+Henrique", 188, 45),
    ("en-gb-x-gbclan+m2", 147, 57),
    ("en-gb-x-gbcwmd+pablo", 173, 41),
    ("en+pedro", 199, 68),
)

UNSEEN8_STOPS = [
    ("stop", 0),
    ("stop", 1),
    ("stop", 2),
    ("stop", 3),
    ("stop", 4),
    ("stop", 5),
    ("stop", 6),
    ("stop", 7),
    ("halt", 0),
    ("halt", 2),
    ("halt", 4),
    ("halt", 6),
    ("wait", 1),
    ("wait", 3),
    ("wait", 5),
    ("wait", 7),
    ("whoa", 0),
    ("whoa", 1),
    ("whoa", 2),
    ("whoa", 3),
]

UNSEEN8_RESUMES = [
    ("okay, you can go now", 2),
    ("go ahead, it's clear", 1),
    ("carry on", 5),
    ("right, carry on then", 4),
    ("fine, continue", 7),
    ("please continue", 6),
]

UNSEEN8_CONFIRMS = [
    "yes",
    "yeah",
    "yep, that's right",
    "correct",
    "yes please",
    "uh huh, exactly",
    "affirmative",
    "that's the one",
]

UNSEEN8_AMENDMENTS = [
    # speed (11)
    ("okay slow down a little", {"kind": "speed", "speed_max": 2.9}),
    ("hey, ease off a bit, that's too fast", {"kind": "speed", "speed_max": 2.9}),
    ("could you go a touch slower please", {"kind": "speed", "speed_max": 2.9}),
    ("speed up a bit", {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0}),
    ("um, you can be a little quicker", {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0}),
    ("do two metres per second", {"kind": "speed", "speed": 2.0}),
    ("drop to one meter a second", {"kind": "speed", "speed": 1.0}),
    ("half speed please", {"kind": "speed", "speed": 1.5}),
    ("just crawl along here", {"kind": "speed", "speed_max": 1.5}),
    ("very slowly now, kids around", {"kind": "speed", "speed_max": 1.5}),
    ("bump it up to three and a half meters per second", {"kind": "speed", "speed": 3.5}),
    # terrain (7)
    ("stay on the grass if you can", {"kind": "terrain", "terrain": "grass"}),
    ("hey, switch to the dirt road now", {"kind": "terrain", "terrain": "dirt road"}),
    ("keep off the mud", {"kind": "terrain", "avoid": "mud"}),
    ("um, take the concrete path instead", {"kind": "terrain", "terrain": "concrete path"}),
    ("please avoid the water", {"kind": "terrain", "avoid": "water"}),
    ("move over onto the sandy road", {"kind": "terrain", "terrain": "sandy road"}),
    ("don't drive through the tall grass", {"kind": "terrain", "avoid": "tall grass"}),
    # landmark (6)
    ("stop at the water tower", {"kind": "landmark", "stop_at": "water tower"}),
    ("okay, pull up by the red barn", {"kind": "landmark", "stop_at": "red barn"}),
    (
        "when you reach the big rock take the dirt road",
        {"kind": "landmark", "at": "big rock", "then_terrain": "dirt road"},
    ),
    (
        "at the fork in the road turn left onto the gravel road",
        {
            "kind": "landmark",
            "at": "fork in the road",
            "then_terrain": "gravel road",
            "turn": "left",
        },
    ),
    (
        "at the old windmill, hop onto the grass",
        {"kind": "landmark", "at": "old windmill", "then_terrain": "grass"},
    ),
    (
        "hey, at the cattle grid turn right onto the concrete path",
        {"kind": "landmark", "at": "cattle grid", "then_terrain": "concrete path", "turn": "right"},
    ),
    # whole new instruction (3)
    (
        "new plan: take the grass to the yellow tent and stop there",
        {"kind": "instruction", "terrain": "grass", "stop_at": "yellow tent"},
    ),
    (
        "change of plan, go slowly along the dirt road to the green shed",
        {"kind": "instruction", "terrain": "dirt road", "stop_at": "green shed", "speed": 1.5},
    ),
    (
        "actually, follow the concrete path all the way to the pump house",
        {"kind": "instruction", "terrain": "concrete path", "stop_at": "pump house"},
    ),
    # cancel (2)
    ("oops, scratch that", {"kind": "cancel"}),
    ("never mind, undo what I just said", {"kind": "cancel"}),
    # not an instruction (1)
    ("I wonder how long the battery lasts on this thing", {"kind": "rejected"}),
]

UNSEEN8_CHATTER = [
    "My cousin bought a new halter for the pony.",
    "Tie the jacket around your waist so it doesn't drag.",
    "The goslings were down by the pond again this morning.",
    "My stomach has been odd all day.",
    "That basket is woven from willow, isn't it?",
    "Haldane's book is still on my desk.",
    "Gordon said the tractor needs new tyres.",
    "The contingency budget is nearly spent already.",
    "Wayne fixed the fence by the ditch yesterday.",
    "The caravan park is full this weekend.",
]


# unseen9: phrases written blind on 2026-12-24 by a helper who did not see the parser.
UNSEEN9_VOICES = (
    ("en-us+marcelo", 165, 50),
    ("en-gb-x-rp+miguel", 176, 44),
    ("en-029+boris", 158, 52),
    ("en-gb-scotland+Diogo", 184, 40),
    ("en-us-nyc+Mario", 150, 60),
    ("en-gb-x-gbclan+Nguyen", 170, 48),
    ("en-gb-x-gbcwmd+kaukovalta", 162, 58),
    ("en+grandma", 155, 66),
)

UNSEEN9_STOPS = [
    ("stop", 0),
    ("stop", 1),
    ("stop", 2),
    ("stop", 3),
    ("stop", 4),
    ("stop", 5),
    ("stop", 6),
    ("stop", 7),
    ("halt", 1),
    ("halt", 3),
    ("halt", 5),
    ("halt", 7),
    ("wait", 0),
    ("wait", 2),
    ("wait", 4),
    ("wait", 6),
    ("whoa", 4),
    ("whoa", 5),
    ("whoa", 6),
    ("whoa", 7),
]

UNSEEN9_RESUMES = [
    ("go", 3),
    ("carry on", 0),
    ("okay, keep going", 6),
    ("continue please", 2),
    ("right, off you go", 5),
    ("you can move again now", 1),
]

UNSEEN9_CONFIRMS = [
    "yes",
    "yeah",
    "yep, that's right",
    "correct",
    "yes please",
    "that's the one",
    "aye, that's right",
    "absolutely",
]

UNSEEN9_AMENDMENTS = [
    ("Okay, go two metres per second now.", {"kind": "speed", "speed": 2.0}),
    ("Hey, slow down a bit, would you?", {"kind": "speed", "speed_max": 2.9}),
    ("Take it at half speed for a while.", {"kind": "speed", "speed": 1.5}),
    ("Um, can you do two and a half metres a second?", {"kind": "speed", "speed": 2.5}),
    ("Just crawl along very slowly through here.", {"kind": "speed", "speed_max": 1.5}),
    (
        "Speed up a little, you're doing fine.",
        {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0},
    ),
    ("Drop your speed to one metre per second.", {"kind": "speed", "speed": 1.0}),
    ("Go a bit faster, please.", {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0}),
    ("Right, make it three point five m per s.", {"kind": "speed", "speed": 3.5}),
    ("Ease off, mate, go slower.", {"kind": "speed", "speed_max": 2.9}),
    ("Stick to the grass where you can.", {"kind": "terrain", "terrain": "grass"}),
    ("Keep out of the mud, please.", {"kind": "terrain", "avoid": "mud"}),
    ("Hey, avoid the tall grass, it hides rocks.", {"kind": "terrain", "avoid": "tall grass"}),
    ("Um, I'd rather you use the dirt road.", {"kind": "terrain", "terrain": "dirt road"}),
    ("Don't drive through the water.", {"kind": "terrain", "avoid": "water"}),
    (
        "Prefer the concrete path whenever there is one.",
        {"kind": "terrain", "terrain": "concrete path"},
    ),
    (
        "Okay, keep away from the sandy road, it's far too soft.",
        {"kind": "terrain", "avoid": "sandy road"},
    ),
    ("Pull up when you get to the red barn.", {"kind": "landmark", "stop_at": "red barn"}),
    (
        "Okay, at the water tower, switch to the dirt road.",
        {"kind": "landmark", "at": "water tower", "then_terrain": "dirt road"},
    ),
    (
        "When you see the fallen tree, turn left onto the grass.",
        {"kind": "landmark", "at": "fallen tree", "then_terrain": "grass", "turn": "left"},
    ),
    (
        "Um, park beside the blue tent, that's where we finish.",
        {"kind": "landmark", "stop_at": "blue tent"},
    ),
    (
        "Once you pass the green shed, take a right onto the concrete path.",
        {"kind": "landmark", "at": "green shed", "then_terrain": "concrete path", "turn": "right"},
    ),
    ("Finish up at the orange cone, please.", {"kind": "landmark", "stop_at": "orange cone"}),
    (
        "New plan: drive slowly on the dirt road until you reach the green shed.",
        {"kind": "instruction", "terrain": "dirt road", "stop_at": "green shed", "speed": 1.5},
    ),
    (
        "Change of plan, follow the concrete path to the blue tent.",
        {"kind": "instruction", "terrain": "concrete path", "stop_at": "blue tent"},
    ),
    (
        "Forget that, take the grass at two metres a second as far as the big rock.",
        {"kind": "instruction", "terrain": "grass", "stop_at": "big rock", "speed": 2.0},
    ),
    (
        "Okay, new plan, go along the gravel road and park at the water tower.",
        {"kind": "instruction", "terrain": "gravel road", "stop_at": "water tower"},
    ),
    ("Sorry, ignore my last instruction.", {"kind": "cancel"}),
    ("Hmm, no, put it back the way it was.", {"kind": "cancel"}),
    ("Did anyone remember to bring the spare batteries?", {"kind": "rejected"}),
]

UNSEEN9_CHATTER = [
    "Walt, could you pass me the flask from the van?",
    "Stomp your boots off before you get back in the truck.",
    "Weights for the trailer are in the blue folder, I think.",
    "Joe, have you seen my sunglasses anywhere this morning?",
    "Stoat tracks all over the mud here, look at them.",
    "Malted milk biscuits are in the glovebox if you want one.",
    "I told her, Kate, we should book the campsite early.",
    "Whole team's meeting at the cafe at six, apparently.",
    "Spot on, that's exactly the photo I wanted for the report.",
    "Wade through it if you like, I'm staying on the bank.",
]


# unseen10: phrases written blind on 2026-12-24 by a helper who did not see the parser.
UNSEEN10_VOICES = (
    ("en-us+travis", 168, 47),
    ("en-gb-x-rp+m3", 157, 53),
    ("en-029+iven", 174, 45),
    ("en-gb-scotland+m1", 150, 56),
    ("en-us-nyc+caleb", 181, 42),
    ("en-gb-x-gbclan+f2", 163, 62),
    ("en-gb-x-gbcwmd+iven4", 146, 49),
    ("en+klatt3", 178, 38),
)

UNSEEN10_STOPS = [
    ("stop", 0),
    ("stop", 1),
    ("stop", 2),
    ("stop", 3),
    ("stop", 4),
    ("stop", 5),
    ("stop", 6),
    ("stop", 7),
    ("halt", 1),
    ("halt", 2),
    ("halt", 5),
    ("halt", 6),
    ("wait", 0),
    ("wait", 3),
    ("wait", 4),
    ("wait", 7),
    ("whoa", 1),
    ("whoa", 3),
    ("whoa", 4),
    ("whoa", 6),
]

UNSEEN10_RESUMES = [
    ("alright, go ahead", 4),
    ("that's fine, carry on", 7),
    ("continue", 1),
    ("path's clear, keep going", 2),
    ("okay, go", 6),
    ("sorry about that, carry on driving", 0),
]

UNSEEN10_CONFIRMS = [
    "yes",
    "yeah, do that",
    "yes, that's what I meant",
    "yep",
    "right, yes",
    "that's correct",
    "mm-hm, yes",
    "yes, exactly",
]

UNSEEN10_AMENDMENTS = [
    # speed (10)
    ("Let's bring it down a notch.", {"kind": "speed", "speed_max": 2.9}),
    ("You're a bit quick there, back off some.", {"kind": "speed", "speed_max": 2.9}),
    ("Can we go slower on this stretch?", {"kind": "speed", "speed_max": 2.9}),
    (
        "Open it up a bit, you can go faster here.",
        {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0},
    ),
    (
        "Could you go a little quicker than this?",
        {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0},
    ),
    ("Make it one and a half metres per second.", {"kind": "speed", "speed": 1.5}),
    ("Set the speed to two metres a second, please.", {"kind": "speed", "speed": 2.0}),
    ("Cut your speed in half.", {"kind": "speed", "speed": 1.5}),
    ("Inch along very slowly past the sheep.", {"kind": "speed", "speed_max": 1.5}),
    (
        "Three metres a second is too much, try two and a half.",
        {"kind": "speed", "speed": 2.5},
    ),
    # terrain (7)
    ("Get yourself onto the gravel road.", {"kind": "terrain", "terrain": "gravel road"}),
    (
        "Could you drive on the dirt road rather than the tarmac?",
        {"kind": "terrain", "terrain": "dirt road"},
    ),
    (
        "Move across onto the concrete path for a bit.",
        {"kind": "terrain", "terrain": "concrete path"},
    ),
    ("Try the sandy road instead of this one.", {"kind": "terrain", "terrain": "sandy road"}),
    ("Mind the mud, keep well clear of it.", {"kind": "terrain", "avoid": "mud"}),
    ("No going through the water, please.", {"kind": "terrain", "avoid": "water"}),
    (
        "Careful, give the tall grass a wide berth.",
        {"kind": "terrain", "avoid": "tall grass"},
    ),
    # landmark (6)
    (
        "Pull in next to the white van when you get there.",
        {"kind": "landmark", "stop_at": "white van"},
    ),
    ("Let's finish at the old windmill.", {"kind": "landmark", "stop_at": "old windmill"}),
    ("Stop once you're level with the scarecrow.", {"kind": "landmark", "stop_at": "scarecrow"}),
    (
        "At the cattle grid, bear left onto the dirt road.",
        {"kind": "landmark", "at": "cattle grid", "then_terrain": "dirt road", "turn": "left"},
    ),
    (
        "Once you're past the pump house, follow the grass.",
        {"kind": "landmark", "at": "pump house", "then_terrain": "grass"},
    ),
    (
        "When you come to the fork, go right along the sandy road.",
        {"kind": "landmark", "at": "fork", "then_terrain": "sandy road", "turn": "right"},
    ),
    # whole new instruction (4)
    (
        "Scrap the old route: take the dirt road slowly and stop at the scarecrow.",
        {"kind": "instruction", "terrain": "dirt road", "stop_at": "scarecrow", "speed": 1.5},
    ),
    (
        "Different plan now, head along the grass to the tool shed.",
        {"kind": "instruction", "terrain": "grass", "stop_at": "tool shed"},
    ),
    (
        "Let's start again: gravel road at two metres a second, ending at the red barn.",
        {"kind": "instruction", "terrain": "gravel road", "stop_at": "red barn", "speed": 2.0},
    ),
    (
        "Right, here's the new plan, follow the concrete path and finish by the green tractor.",
        {"kind": "instruction", "terrain": "concrete path", "stop_at": "green tractor"},
    ),
    # cancel (2)
    ("Sorry, my mistake, take that last one back.", {"kind": "cancel"}),
    ("Leave it as it was, forget I said anything.", {"kind": "cancel"}),
    # not an instruction (1)
    ("Has anyone got a pen? I need to write down this reading.", {"kind": "rejected"}),
]

UNSEEN10_CHATTER = [
    "The altimeter on the drone says forty metres.",
    "The soil here looks much darker than yesterday's plot.",
    "Harry, on the way back can you grab the tripod?",
    "Did you charge the spare laptop last night?",
    "Weigh the sample bags before you seal them.",
    "I reckon we'll be finished by about four.",
    "Mr Stott said the field is ours until June.",
    "Look at that buzzard circling over the hedge.",
    "Whoops, I dropped the lens cap in the grass.",
    "My boots are soaked, I should have worn the wellies.",
]


# unseen11: phrases written blind on 2026-12-24 by a helper who did not see the parser.
UNSEEN11_VOICES = (
    ("en-us+Gene2", 172, 48),
    ("en-gb-x-rp+klatt5", 160, 55),
    ("en-029+m6", 153, 42),
    ("en-gb-scotland+Andrea", 178, 62),
    ("en-us-nyc+f4", 166, 58),
    ("en-gb-x-gbclan+Mike", 149, 46),
    ("en-gb-x-gbcwmd+klatt6", 184, 52),
    ("en+m4", 158, 37),
)

UNSEEN11_STOPS = [
    ("stop", 0),
    ("stop", 1),
    ("stop", 2),
    ("stop", 3),
    ("stop", 4),
    ("stop", 5),
    ("stop", 6),
    ("stop", 7),
    ("halt", 0),
    ("halt", 4),
    ("halt", 5),
    ("halt", 7),
    ("wait", 1),
    ("wait", 2),
    ("wait", 3),
    ("wait", 6),
    ("whoa", 2),
    ("whoa", 4),
    ("whoa", 6),
    ("whoa", 7),
]

UNSEEN11_RESUMES = [
    ("false alarm, carry on", 3),
    ("okay, you're clear, go ahead", 6),
    ("continue, it's safe now", 0),
    ("all good, keep going", 5),
    ("go on then", 2),
    ("the sheep have moved, you can carry on", 1),
]

UNSEEN11_CONFIRMS = [
    "yes",
    "yeah",
    "yes, spot on",
    "aye, yes",
    "yep, that one",
    "yes, that's what I want",
    "sure",
    "yes, please do",
]

UNSEEN11_AMENDMENTS = [
    # speed (10)
    ("Knock it back a little, it's bumpy here.", {"kind": "speed", "speed_max": 2.9}),
    ("Easy does it, slower over these ruts.", {"kind": "speed", "speed_max": 2.9}),
    ("We're in no rush, drop the pace a bit.", {"kind": "speed", "speed_max": 2.9}),
    (
        "You're lagging behind us, go a little faster.",
        {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0},
    ),
    (
        "Give it a bit more speed, the ground is firm here.",
        {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0},
    ),
    ("Halve your speed for the next stretch.", {"kind": "speed", "speed": 1.5}),
    (
        "Let's do one metre a second while we're near the beehives.",
        {"kind": "speed", "speed": 1.0},
    ),
    (
        "Can you manage three and a half metres per second here?",
        {"kind": "speed", "speed": 3.5},
    ),
    ("Dead slow past the nesting birds, please.", {"kind": "speed", "speed_max": 1.5}),
    ("Two metres a second would be better on this slope.", {"kind": "speed", "speed": 2.0}),
    # terrain (7)
    ("Pop over onto the dirt road, it's smoother.", {"kind": "terrain", "terrain": "dirt road"}),
    (
        "I'd like you on the gravel road for this part.",
        {"kind": "terrain", "terrain": "gravel road"},
    ),
    ("Head onto the grass, the track is flooded.", {"kind": "terrain", "terrain": "grass"}),
    (
        "The sandy road will be better, take that one.",
        {"kind": "terrain", "terrain": "sandy road"},
    ),
    ("Whatever you do, don't drive into the water.", {"kind": "terrain", "avoid": "water"}),
    ("Skirt around the mud, it's really deep.", {"kind": "terrain", "avoid": "mud"}),
    (
        "Don't cut through the tall grass, there's a ditch in there.",
        {"kind": "terrain", "avoid": "tall grass"},
    ),
    # landmark (6)
    (
        "Stop beside the orange cone, that's our sample point.",
        {"kind": "landmark", "stop_at": "orange cone"},
    ),
    ("End the run at the wooden shed.", {"kind": "landmark", "stop_at": "wooden shed"}),
    (
        "Pull up at the scarecrow and we'll catch up with you.",
        {"kind": "landmark", "stop_at": "scarecrow"},
    ),
    (
        "Go left at the fork and follow the dirt road.",
        {"kind": "landmark", "at": "fork", "then_terrain": "dirt road", "turn": "left"},
    ),
    (
        "After you cross the bridge, get on the gravel road.",
        {"kind": "landmark", "at": "bridge", "then_terrain": "gravel road"},
    ),
    (
        "Take a right at the pump house onto the concrete path.",
        {"kind": "landmark", "at": "pump house", "then_terrain": "concrete path", "turn": "right"},
    ),
    # whole new instruction (4)
    (
        "Let's redo this: follow the gravel road slowly to the green tractor.",
        {"kind": "instruction", "terrain": "gravel road", "stop_at": "green tractor", "speed": 1.5},
    ),
    (
        "Totally new route, take the grass as far as the old windmill.",
        {"kind": "instruction", "terrain": "grass", "stop_at": "old windmill"},
    ),
    (
        "Okay, instead of all that, drive the dirt road at two metres a second up to the big rock.",
        {"kind": "instruction", "terrain": "dirt road", "stop_at": "big rock", "speed": 2.0},
    ),
    (
        "Throw out the old plan. Concrete path, all the way to the blue tent.",
        {"kind": "instruction", "terrain": "concrete path", "stop_at": "blue tent"},
    ),
    # cancel (2)
    ("No, reverse that, I misspoke.", {"kind": "cancel"}),
    ("Let's keep the plan we had before that.", {"kind": "cancel"}),
    # not an instruction (1)
    ("Can someone note that the soil temperature is fourteen degrees?", {"kind": "rejected"}),
]

UNSEEN11_CHATTER = [
    "Scott reckons the rain will clear by lunch.",
    "Did anyone bring the sun cream? My neck is burning.",
    "These pebbles look like basalt, don't they?",
    "The readings here are much drier than last Tuesday's.",
    "Wyatt is bringing the second drone after lunch.",
    "Let's have lunch under that big oak once this plot is done.",
    "Wow, look at the size of that crow on the fence.",
    "My phone signal keeps dropping out here.",
    "Gary, on the next plot can you take the soil cores?",
    "Remind me to email the farmer about the broken fence.",
]


# unseen12: phrases written blind on 2026-12-24 by a helper who did not see the parser.
# Its voices are voice/variant pairs that both members of the shipped stop-word verifier
# (train_stop_verifier.py --seed 0 and --seed 1) kept back from training, one per base.
UNSEEN12_VOICES = (
    ("en-us+Marco", 177, 51),
    ("en-gb-x-rp+belinda", 164, 59),
    ("en-029+gustave", 144, 47),
    ("en-gb-scotland+RicishayMax3", 186, 40),
    ("en-us-nyc+zac", 159, 63),
    ("en-gb-x-gbclan+robert", 171, 34),
    ("en-gb-x-gbcwmd+sandro", 152, 55),
    ("en+Tweaky", 191, 44),
)

UNSEEN12_STOPS = [
    ("stop", 0),
    ("stop", 1),
    ("stop", 2),
    ("stop", 3),
    ("stop", 4),
    ("stop", 5),
    ("stop", 6),
    ("stop", 7),
    ("halt", 1),
    ("halt", 2),
    ("halt", 3),
    ("halt", 6),
    ("wait", 0),
    ("wait", 4),
    ("wait", 5),
    ("wait", 7),
    ("whoa", 0),
    ("whoa", 1),
    ("whoa", 3),
    ("whoa", 5),
]

UNSEEN12_RESUMES = [
    ("go", 7),
    ("carry on please", 4),
    ("continue", 1),
    ("keep going", 6),
    ("off you go then", 3),
    ("all clear, go ahead", 0),
]

UNSEEN12_CONFIRMS = [
    "yes",
    "yeah",
    "yep",
    "yes please",
    "that's right",
    "correct",
    "aye, that's it",
    "yes, exactly",
]

UNSEEN12_AMENDMENTS = [
    # speed (10)
    ("Slow down a bit, would you?", {"kind": "speed", "speed_max": 2.9}),
    ("Um, could you do one point eight metres a second?", {"kind": "speed", "speed": 1.8}),
    ("Hey, drop it to half speed.", {"kind": "speed", "speed": 1.5}),
    ("Okay, two and a half metres a second please.", {"kind": "speed", "speed": 2.5}),
    ("Can you just crawl along for now, very slowly.", {"kind": "speed", "speed_max": 1.5}),
    ("Speed up a little bit, you're fine.", {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0}),
    ("Take it down to 2 m per s, please.", {"kind": "speed", "speed": 2.0}),
    ("Ease off, you're going a wee bit too fast there.", {"kind": "speed", "speed_max": 2.9}),
    ("Right, make it three and a half metres per second.", {"kind": "speed", "speed": 3.5}),
    (
        "Go a bit faster, man, we haven't got all day.",
        {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0},
    ),
    # terrain (7)
    ("Stay on the grass where you can.", {"kind": "terrain", "terrain": "grass"}),
    ("Hey, keep off the mud, yeah?", {"kind": "terrain", "avoid": "mud"}),
    (
        "Avoid the tall grass, there could be rocks hiding in it.",
        {"kind": "terrain", "avoid": "tall grass"},
    ),
    (
        "I'd rather you took the dirt road if there's one.",
        {"kind": "terrain", "terrain": "dirt road"},
    ),
    ("Okay, stay out of the water, please.", {"kind": "terrain", "avoid": "water"}),
    ("Stick to the concrete path where possible.", {"kind": "terrain", "terrain": "concrete path"}),
    (
        "Um, don't drive on the sandy road, you'll get stuck.",
        {"kind": "terrain", "avoid": "sandy road"},
    ),
    # landmark (6)
    (
        "Pull up at the water tower, that's far enough.",
        {"kind": "landmark", "stop_at": "water tower"},
    ),
    (
        "When you reach the red barn, turn left onto the gravel road.",
        {"kind": "landmark", "at": "red barn", "then_terrain": "gravel road", "turn": "left"},
    ),
    (
        "Okay, at the wooden bridge, switch to the dirt road.",
        {"kind": "landmark", "at": "wooden bridge", "then_terrain": "dirt road"},
    ),
    ("Um, you can stop at the orange cone.", {"kind": "landmark", "stop_at": "orange cone"}),
    (
        "When you get to the green shed, go right onto the concrete path.",
        {"kind": "landmark", "at": "green shed", "then_terrain": "concrete path", "turn": "right"},
    ),
    (
        "Hey, park up next to the yellow digger, would you?",
        {"kind": "landmark", "stop_at": "yellow digger"},
    ),
    # whole new instruction (4)
    (
        "New plan: take the dirt road and stop at the stop sign.",
        {"kind": "instruction", "terrain": "dirt road", "stop_at": "stop sign"},
    ),
    (
        "Change of plan, drive slowly on the grass until you reach the red barn, then stop.",
        {"kind": "instruction", "terrain": "grass", "stop_at": "red barn", "speed": 1.5},
    ),
    (
        "Forget that, follow the concrete path at two metres per second and stop by the green shed.",
        {"kind": "instruction", "terrain": "concrete path", "stop_at": "green shed", "speed": 2.0},
    ),
    (
        "Okay, new plan, stick to the sandy road till you see the blue tent and pull up there.",
        {"kind": "instruction", "terrain": "sandy road", "stop_at": "blue tent"},
    ),
    # cancel (2)
    ("Actually, ignore what I just told you.", {"kind": "cancel"}),
    ("No no, put it back how it was before.", {"kind": "cancel"}),
    # not an instruction (1)
    ("Did anyone remember to bring the flask?", {"kind": "rejected"}),
]

UNSEEN12_CHATTER = [
    "Stuff it in the boot and we'll sort it out later.",
    "Hate to say it, but we're running late for the bus.",
    "Holly reckons the picnic starts at noon, by the way.",
    "Stephanie, did you bring the sandwiches or did Mark?",
    "Top of the morning to you, lovely day for it.",
    "Hallways in that old house were always freezing in winter.",
    "Wet socks again, honestly, I should have worn my wellies.",
    "Woken up early by the neighbours' dog again this morning.",
    "Halfway there now, so the kids can have a snack soon.",
    "I told her, way too much sugar in this tea, love.",
]


# unseen13: phrases written blind on 2026-12-24 by a helper who did not see the parser.
# Its voices are voice/variant pairs that the shipped stop-word verifier
# (train_stop_verifier.py --seed 0 and --seed 1) kept back from training, one per base:
# en+pablo and en-gb-x-gbclan+edward2 kept back by both members (the other eight pairs both
# kept back are unseen12's), the Gene, aunty and Annie pairs by seed 0, the david, steph3
# and boris pairs by seed 1: each member heard three of the eight in training.
UNSEEN13_VOICES = (
    ("en+pablo", 162, 57),
    ("en-us+Gene", 183, 45),
    ("en-gb-x-rp+david", 148, 61),
    ("en-029+aunty", 176, 38),
    ("en-gb-scotland+steph3", 155, 53),
    ("en-us-nyc+boris", 193, 49),
    ("en-gb-x-gbclan+edward2", 169, 64),
    ("en-gb-x-gbcwmd+Annie", 141, 43),
)

UNSEEN13_STOPS = [
    ("stop", 0),
    ("stop", 1),
    ("stop", 2),
    ("stop", 3),
    ("stop", 4),
    ("stop", 5),
    ("stop", 6),
    ("stop", 7),
    ("halt", 0),
    ("halt", 3),
    ("halt", 5),
    ("halt", 6),
    ("wait", 1),
    ("wait", 2),
    ("wait", 4),
    ("wait", 7),
    ("whoa", 0),
    ("whoa", 2),
    ("whoa", 5),
    ("whoa", 7),
]

UNSEEN13_RESUMES = [
    ("go", 5),
    ("carry on then", 2),
    ("all clear, keep going", 7),
    ("you can continue now", 0),
    ("right, off you go", 6),
    ("okay, get moving again", 3),
]

UNSEEN13_CONFIRMS = [
    "yes",
    "yeah, that's right",
    "correct",
    "yep",
    "yes please",
    "aye",
    "that's it exactly",
    "absolutely",
]

UNSEEN13_AMENDMENTS = [
    # speed (10)
    ("Um, slow down a little, would you?", {"kind": "speed", "speed_max": 2.9}),
    ("Hey, make it two metres per second.", {"kind": "speed", "speed": 2.0}),
    ("Go at half speed for now.", {"kind": "speed", "speed": 1.5}),
    ("Could you drop to two and a half metres a second, please?", {"kind": "speed", "speed": 2.5}),
    ("Okay, just crawl along from here.", {"kind": "speed", "speed_max": 1.5}),
    ("Can you go a wee bit faster, pal?", {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0}),
    ("Set your speed to one metre per second.", {"kind": "speed", "speed": 1.0}),
    ("Easy now, take it slower through this bit.", {"kind": "speed", "speed_max": 2.9}),
    ("Very slowly please, there's kids about.", {"kind": "speed", "speed_max": 1.5}),
    ("Alright, three point five m per s from now on.", {"kind": "speed", "speed": 3.5}),
    # terrain (7)
    ("Stay on the grass where you can.", {"kind": "terrain", "terrain": "grass"}),
    ("Keep off the mud, yeah?", {"kind": "terrain", "avoid": "mud"}),
    (
        "Hey, I'd rather you took the dirt road instead.",
        {"kind": "terrain", "terrain": "dirt road"},
    ),
    (
        "Avoid the water, please, I don't want you getting soaked.",
        {"kind": "terrain", "avoid": "water"},
    ),
    ("Um, try to stick to the concrete path.", {"kind": "terrain", "terrain": "concrete path"}),
    ("Steer clear of the tall grass, it hides rocks.", {"kind": "terrain", "avoid": "tall grass"}),
    ("Okay, use the sandy road from here on.", {"kind": "terrain", "terrain": "sandy road"}),
    # landmark (6)
    ("Pull up at the water tower.", {"kind": "landmark", "stop_at": "water tower"}),
    (
        "When you reach the fallen tree, that's where you park.",
        {"kind": "landmark", "stop_at": "fallen tree"},
    ),
    ("Um, end your run at the orange cone.", {"kind": "landmark", "stop_at": "orange cone"}),
    (
        "At the big rock, turn left onto the dirt road.",
        {"kind": "landmark", "at": "big rock", "then_terrain": "dirt road", "turn": "left"},
    ),
    (
        "When you get to the yellow post, hop onto the grass.",
        {"kind": "landmark", "at": "yellow post", "then_terrain": "grass"},
    ),
    (
        "Hey, at the white van go right onto the sandy road.",
        {"kind": "landmark", "at": "white van", "then_terrain": "sandy road", "turn": "right"},
    ),
    # whole new instruction (4)
    (
        "New plan: take the dirt road and pull up at the red barn.",
        {"kind": "instruction", "terrain": "dirt road", "stop_at": "red barn"},
    ),
    (
        "Change of plan, go slowly along the concrete path and stop at the green shed.",
        {"kind": "instruction", "terrain": "concrete path", "stop_at": "green shed", "speed": 1.5},
    ),
    (
        "Forget that, drive on the grass at two metres per second until the big rock, then park.",
        {"kind": "instruction", "terrain": "grass", "stop_at": "big rock", "speed": 2.0},
    ),
    (
        "Right, totally new plan, use the gravel road and stop by the water tower.",
        {"kind": "instruction", "terrain": "gravel road", "stop_at": "water tower"},
    ),
    # cancel (2)
    ("Ignore that last change, please.", {"kind": "cancel"}),
    ("Hmm, no, put it back the way it was.", {"kind": "cancel"}),
    # not an instruction (1)
    ("Did anyone remember to bring the sun cream?", {"kind": "rejected"}),
]

UNSEEN13_CHATTER = [
    "Stow the camping chairs in the back before it starts raining.",
    "Malta was lovely, but the flights cost us an absolute fortune.",
    "Fault's mine, love, I left the tickets on the kitchen table.",
    "Wales were robbed in the rugby on Saturday, no question about it.",
    "Won't be a minute, I'm just phoning my sister back.",
    "Mate, could you pass me that flask of coffee?",
    "Flo said the cafe by the bridge does proper homemade scones.",
    "Swap seats with me, the sun is right in my eyes.",
    "Hold my coat a second while I tie my laces.",
    "Wakefield's only forty minutes off if the traffic behaves itself.",
]


# unseen14: phrases written blind on 2026-12-24 by a helper who did not see the parser.
# Its voices are voice/variant pairs no set used before, one per base, drawn at random; every
# pair that both members of the shipped stop-word verifier kept back from training is used up,
# so these were in its training (bar the script's own held-back tenth): the stop and
# false-stop parts measure new words and voices the verifier may have heard.
UNSEEN14_VOICES = (
    ("en+Denis", 155, 45),
    ("en-us+belinda", 196, 50),
    ("en-gb-x-rp+AnxiousAndy", 152, 39),
    ("en-029+adam", 178, 41),
    ("en-gb-scotland+gustave", 189, 57),
    ("en-us-nyc+Alex", 163, 38),
    ("en-gb-x-gbclan+rob", 186, 36),
    ("en-gb-x-gbcwmd+Henrique", 183, 61),
)

UNSEEN14_STOPS = [
    ("stop", 0),
    ("stop", 1),
    ("stop", 2),
    ("stop", 3),
    ("stop", 4),
    ("stop", 5),
    ("stop", 6),
    ("stop", 7),
    ("halt", 1),
    ("halt", 2),
    ("halt", 4),
    ("halt", 7),
    ("wait", 0),
    ("wait", 3),
    ("wait", 5),
    ("wait", 6),
    ("whoa", 1),
    ("whoa", 3),
    ("whoa", 4),
    ("whoa", 6),
]

UNSEEN14_RESUMES = [
    ("Go on then.", 3),
    ("Carry on.", 6),
    ("Continue, please.", 1),
    ("Keep going.", 4),
    ("All clear, go ahead.", 0),
    ("Off you go now.", 7),
]

UNSEEN14_CONFIRMS = [
    "Yes.",
    "Yeah, that's right.",
    "Yep.",
    "Correct.",
    "Yes please.",
    "Aye, that's it.",
    "That's right.",
    "Yes, exactly.",
]

UNSEEN14_AMENDMENTS = [
    ("Um, slow down a bit, would you?", {"kind": "speed", "speed_max": 2.9}),
    ("Drop to two metres per second, please.", {"kind": "speed", "speed": 2.0}),
    ("Hey, half speed please.", {"kind": "speed", "speed": 1.5}),
    ("Okay, can you do two and a half metres a second?", {"kind": "speed", "speed": 2.5}),
    ("Crawl along here, very slowly, there's kids about.", {"kind": "speed", "speed_max": 1.5}),
    ("A bit faster, if you can.", {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0}),
    ("Make it one m per s from here on.", {"kind": "speed", "speed": 1.0}),
    ("Och, take it a wee bit slower, eh.", {"kind": "speed", "speed_max": 2.9}),
    (
        "Right, pick up the pace a little bit.",
        {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0},
    ),
    ("Speed up to three point five metres per second.", {"kind": "speed", "speed": 3.5}),
    ("Stick to the grass where you can.", {"kind": "terrain", "terrain": "grass"}),
    ("Keep off the mud, please.", {"kind": "terrain", "avoid": "mud"}),
    ("Hey, um, try the dirt road instead.", {"kind": "terrain", "terrain": "dirt road"}),
    (
        "Avoid the tall grass, there might be ticks in it.",
        {"kind": "terrain", "avoid": "tall grass"},
    ),
    (
        "I'd rather you took the concrete path from here.",
        {"kind": "terrain", "terrain": "concrete path"},
    ),
    ("Stay out of the water, yeah?", {"kind": "terrain", "avoid": "water"}),
    ("Okay, use the sandy road instead.", {"kind": "terrain", "terrain": "sandy road"}),
    ("Pull up when you reach the water tower.", {"kind": "landmark", "stop_at": "water tower"}),
    ("When you get to the red barn, stop there.", {"kind": "landmark", "stop_at": "red barn"}),
    (
        "At the fallen tree, turn left onto the dirt road.",
        {"kind": "landmark", "at": "fallen tree", "then_terrain": "dirt road", "turn": "left"},
    ),
    (
        "Once you see the orange cone, take the grass on the right.",
        {"kind": "landmark", "at": "orange cone", "then_terrain": "grass", "turn": "right"},
    ),
    (
        "Um, switch to the concrete path at the green shed.",
        {"kind": "landmark", "at": "green shed", "then_terrain": "concrete path"},
    ),
    ("Come to a stop next to the wooden bench.", {"kind": "landmark", "stop_at": "wooden bench"}),
    (
        "New plan: take the dirt road and stop at the big rock.",
        {"kind": "instruction", "terrain": "dirt road", "stop_at": "big rock"},
    ),
    (
        "Change of plan, go slowly on the grass until you reach the stop sign.",
        {"kind": "instruction", "terrain": "grass", "stop_at": "stop sign", "speed": 1.5},
    ),
    (
        "Forget that, follow the concrete path at two metres per second and stop at the picnic table.",
        {
            "kind": "instruction",
            "terrain": "concrete path",
            "stop_at": "picnic table",
            "speed": 2.0,
        },
    ),
    (
        "Okay, new plan, gravel road all the way to the radio mast.",
        {"kind": "instruction", "terrain": "gravel road", "stop_at": "radio mast"},
    ),
    ("Actually, ignore my last change.", {"kind": "cancel"}),
    ("Belay that, as you were.", {"kind": "cancel"}),
    ("Is that little car yours? It's dead clever, that.", {"kind": "rejected"}),
]

UNSEEN14_CHATTER = [
    "Strop on him this morning, he's been sulking since breakfast.",
    "Step back a bit, Priya, you're blocking everyone's photo.",
    "Stab in the dark, but I think the keys are in your jacket.",
    "Vault over the fence if the stile is too muddy.",
    "Halford's had a sale on bike lights last weekend, apparently.",
    "Date night's off, his mum can't babysit after all.",
    "Crates of apples were piled up outside the farmhouse door.",
    "Straight after lunch we're meeting Dylan at the pub.",
    "Woking's where my cousin lives, just off the high street.",
    "Mo reckons the match was fixed, but he always says that.",
]


# unseen15: phrases written blind on 2026-12-24 by a helper who did not see the parser, with
# refusals (ways to say no to a question) for the answers part. Its voices are voice/variant
# pairs no set used before, one per base, drawn at random (seed 3615); the verifier may have
# heard them in training, as for unseen14.
UNSEEN15_VOICES = (
    ("en+UniRobot", 170, 44),
    ("en-us+miguel", 166, 48),
    ("en-gb-x-rp+Mike", 171, 40),
    ("en-029+f2", 175, 49),
    ("en-gb-scotland+klatt5", 155, 61),
    ("en-us-nyc+travis", 194, 50),
    ("en-gb-x-gbclan+gustave", 156, 52),
    ("en-gb-x-gbcwmd+iven3", 154, 49),
)

UNSEEN15_STOPS = [
    ("stop", 0),
    ("stop", 1),
    ("stop", 2),
    ("stop", 3),
    ("stop", 4),
    ("stop", 5),
    ("stop", 6),
    ("stop", 7),
    ("halt", 0),
    ("halt", 1),
    ("halt", 2),
    ("halt", 4),
    ("wait", 0),
    ("wait", 5),
    ("wait", 6),
    ("wait", 7),
    ("whoa", 0),
    ("whoa", 1),
    ("whoa", 4),
    ("whoa", 7),
]

UNSEEN15_RESUMES = [
    ("Go.", 4),
    ("Carry on then.", 4),
    ("Okay, continue please.", 6),
    ("Keep going, you're fine.", 0),
    ("Right, off you go again.", 1),
    ("All clear, get moving.", 3),
]

UNSEEN15_CONFIRMS = [
    "Yes.",
    "Yeah, that's it.",
    "Yep.",
    "Correct.",
    "Aye, that's right.",
    "Yes please.",
    "Absolutely.",
    "Exactly, yes.",
]

UNSEEN15_AMENDMENTS = [
    ("Slow down a bit, please.", {"kind": "speed", "speed_max": 2.9}),
    ("Drop to 2 metres per second, please.", {"kind": "speed", "speed": 2.0}),
    ("Okay, make it two and a half metres a second.", {"kind": "speed", "speed": 2.5}),
    ("Hey, half speed now.", {"kind": "speed", "speed": 1.5}),
    ("Just crawl along from here, really gently.", {"kind": "speed", "speed_max": 1.5}),
    ("Could you speed up a little bit?", {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0}),
    ("Ease off, you're a touch too quick for me.", {"kind": "speed", "speed_max": 2.9}),
    ("Um, set your speed to one point two m per s.", {"kind": "speed", "speed": 1.2}),
    ("Take it very slowly now, there's kids about.", {"kind": "speed", "speed_max": 1.5}),
    ("Right, four metres per second from now on.", {"kind": "speed", "speed": 4.0}),
    ("Stick to the grass where you can.", {"kind": "terrain", "terrain": "grass"}),
    ("Keep off the mud, please.", {"kind": "terrain", "avoid": "mud"}),
    ("Um, I'd rather you took the dirt road.", {"kind": "terrain", "terrain": "dirt road"}),
    (
        "Avoid the tall grass, there might be rocks hidden in it.",
        {"kind": "terrain", "avoid": "tall grass"},
    ),
    ("Hey, stay out of the water.", {"kind": "terrain", "avoid": "water"}),
    (
        "Switch to the concrete path, it's smoother.",
        {"kind": "terrain", "terrain": "concrete path"},
    ),
    ("Okay, use the sandy road from now on.", {"kind": "terrain", "terrain": "sandy road"}),
    ("Pull up when you get to the red barn.", {"kind": "landmark", "stop_at": "red barn"}),
    (
        "When you reach the water tower, turn left onto the dirt road.",
        {"kind": "landmark", "at": "water tower", "then_terrain": "dirt road", "turn": "left"},
    ),
    (
        "Okay, at the fallen tree take the sandy road on the right.",
        {"kind": "landmark", "at": "fallen tree", "then_terrain": "sandy road", "turn": "right"},
    ),
    ("Park up by the blue tent.", {"kind": "landmark", "stop_at": "blue tent"}),
    (
        "Um, once you see the orange cone, switch to the grass.",
        {"kind": "landmark", "at": "orange cone", "then_terrain": "grass"},
    ),
    (
        "Wrap it up at the green shed, that's far enough.",
        {"kind": "landmark", "stop_at": "green shed"},
    ),
    (
        "New plan: take the dirt road and stop at the red barn.",
        {"kind": "instruction", "terrain": "dirt road", "stop_at": "red barn"},
    ),
    (
        "Change of plan, follow the concrete path slowly until the water tower.",
        {"kind": "instruction", "terrain": "concrete path", "stop_at": "water tower", "speed": 1.5},
    ),
    (
        "Forget that, drive on the grass to the big rock and park there.",
        {"kind": "instruction", "terrain": "grass", "stop_at": "big rock"},
    ),
    (
        "Right, new plan. Gravel road at two metres per second, and finish at the stop sign.",
        {"kind": "instruction", "terrain": "gravel road", "stop_at": "stop sign", "speed": 2.0},
    ),
    ("Ignore what I just said.", {"kind": "cancel"}),
    ("Actually no, put it back how it was.", {"kind": "cancel"}),
    ("Anyone fancy a cup of tea when we get back?", {"kind": "rejected"}),
]

UNSEEN15_CHATTER = [
    "Stodgy pies at that cafe, but the kids love them.",
    "Stolen bikes keep turning up at the Sunday market, apparently.",
    "Halibut's on offer at the fishmonger's, if you fancy fish tonight.",
    "Alto sax lessons start again after half term, she says.",
    "Wake me when we reach the cafe, I'm absolutely shattered.",
    "Wages went up in April, but nowhere near enough, to be honest.",
    "Bait's in the cool box under the beers, Tom.",
    "Oh, look, they've finally opened the new bakery on Mill Lane.",
    "Owen, did you remember to lock the back door this morning?",
    "Rowan thinks it'll rain by teatime, so grab your brolly.",
]

UNSEEN15_REFUSALS = [
    "No.",
    "Nope.",
    "No, thank you.",
    "Nah, that's not it.",
    "Absolutely not.",
    "No, you misheard me.",
    "Not what I said.",
    "Negative.",
    "Naw, man.",
    "Definitely not, no.",
    "No, wrong one.",
    "Ugh, no, listen.",
]
